#include "pipeline/eval/evaluate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "pipeline/core/error.h"
#include "pipeline/eval/overlay.h"
#include "pipeline/eval/trajectory_error.h"
#include "pipeline/io/atomic_file.h"
#include "pipeline/io/campaign.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"

namespace rs {

void EvaluateOptions::Visit(FieldVisitor& v) {
  v.Field("max_time_difference_s", &max_time_difference_s,
          "nearest-timestamp association tolerance (s)");
  v.Field("align", &align, "none: ground-truth frame as is; se2: Umeyama fit without scale");
  v.Field("rpe_delta", &rpe_delta, "RPE pair spacing in rpe_delta_unit");
  v.Field("rpe_delta_unit", &rpe_delta_unit, "m (path length) or frames");
  v.Field("table_statistic", &table_statistic, "ATE statistic in the table: rmse|mean|median");
  v.Field("session_within_m", &session_within_m,
          "a session is within this of the truth when its mean position error is (m)");
  v.Field("plot_width_px", &plot_width_px, "overlay PNG width (px)");
  v.Field("plot_height_px", &plot_height_px, "overlay PNG height (px)");
}

void EvaluateOptions::Check() const {
  Require(max_time_difference_s >= 0.0, "max_time_difference_s", "must be >= 0");
  Require(align == "none" || align == "se2", "align", "must be 'none' or 'se2'");
  Require(rpe_delta > 0.0, "rpe_delta", "must be > 0");
  Require(rpe_delta_unit == "m" || rpe_delta_unit == "frames", "rpe_delta_unit",
          "must be 'm' or 'frames'");
  Require(table_statistic == "rmse" || table_statistic == "mean" || table_statistic == "median",
          "table_statistic", "must be rmse, mean or median");
  Require(session_within_m > 0.0, "session_within_m", "must be > 0");
  Require(plot_width_px >= 200 && plot_width_px <= 8000, "plot_width_px", "must be in [200, 8000]");
  Require(plot_height_px >= 200 && plot_height_px <= 8000, "plot_height_px",
          "must be in [200, 8000]");
}

const std::vector<std::string>& TrajectoryNames() {
  static const std::vector<std::string> names = {"odometry", "wifi", "lte", "fused", "lidar"};
  return names;
}

std::pair<std::string, std::string> ParseNamedPath(const std::string& text) {
  const size_t eq = text.find('=');
  const std::string name = eq == std::string::npos ? "" : text.substr(0, eq);
  const auto& names = TrajectoryNames();
  if (eq == std::string::npos || eq + 1 == text.size() ||
      std::find(names.begin(), names.end(), name) == names.end()) {
    throw InputError(
        "--trajectory", 0,
        "'" + text + "': expected NAME=PATH with NAME odometry, wifi, lte, fused or lidar");
  }
  return {name, text.substr(eq + 1)};
}

namespace {

struct Evaluated {
  std::string name;
  int num_poses = 0;
  AteResult ate;
  RpeResult rpe;
  std::vector<SessionError> sessions;  // Empty for a single-session campaign.
};

Json StatsJson(const ErrorStats& s) {
  return {{"n", s.n},     {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
          {"std", s.std}, {"min", s.min},   {"max", s.max}};
}

double Statistic(const ErrorStats& s, const std::string& which) {
  return which == "mean" ? s.mean : which == "median" ? s.median : s.rmse;
}

std::string Fmt(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, value);
  return buf;
}

struct Summary {
  std::string name;
  double duration_s, gt_length_m, odo_length_m;
  double tx_per_scan[2], tx_total[2];      // wifi, lte
  std::vector<std::string> session_names;  // From "sessions" (optional); empty = one session.
  std::vector<double> session_starts_s;    // t_start_s of each session after the first.
};

// The optional "sessions" list of a campaign summary: names and start times, increasing.
void ReadSummarySessions(const Json& doc, const std::string& path, Summary* s) {
  if (!doc.contains("sessions")) return;
  const Json& list = GetArray(doc, "sessions", path, "");
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string where = "sessions[" + std::to_string(k) + "]";
    if (!list[k].is_object() || !list[k].contains("name") || !list[k]["name"].is_string()) {
      throw InputError(path, 0, where + ".name: expected a string");
    }
    s->session_names.push_back(list[k]["name"].get<std::string>());
    const double t = GetNumber(list[k], "t_start_s", path, where);
    if (k > 0 && !s->session_starts_s.empty() && !(t > s->session_starts_s.back())) {
      throw InputError(path, 0, where + ".t_start_s: not increasing");
    }
    if (k > 0) s->session_starts_s.push_back(t);
  }
}

Summary ReadSummary(const std::string& path) {
  const Json doc = ReadJsonFile(path);
  CheckSchema(doc, path, "radioslam.campaign_summary", 1);
  Summary s;
  s.name = doc.contains("name") && doc["name"].is_string() ? doc["name"].get<std::string>() : "";
  s.duration_s = GetNumber(doc, "duration_s", path, "");
  s.gt_length_m = GetNumber(doc, "ground_truth_length_m", path, "");
  s.odo_length_m = GetNumber(doc, "odometry_length_m", path, "");
  const char* techs[2] = {"wifi", "lte"};
  for (int k = 0; k < 2; ++k) {
    if (!doc.contains(techs[k]) || !doc[techs[k]].is_object()) {
      throw InputError(path, 0, std::string(techs[k]) + ": missing object");
    }
    s.tx_per_scan[k] = GetNumber(doc[techs[k]], "transmitters_per_scan", path, techs[k]);
    s.tx_total[k] = GetNumber(doc[techs[k]], "num_transmitters", path, techs[k]);
  }
  ReadSummarySessions(doc, path, &s);
  return s;
}

std::string TableMarkdown(const Summary& c, const std::vector<Evaluated>& results,
                          const EvaluateOptions& o) {
  std::map<std::string, const Evaluated*> by_name;
  for (const Evaluated& e : results) by_name[e.name] = &e;
  const Evaluated* odo = by_name.count("odometry") ? by_name["odometry"] : nullptr;
  const std::pair<const char*, const char*> columns[5] = {{"odometry", "Odometry error (m)"},
                                                          {"wifi", "WiFi SLAM error (m)"},
                                                          {"lte", "LTE SLAM error (m)"},
                                                          {"fused", "WiFi+LTE SLAM error (m)"},
                                                          {"lidar", "Radio+LiDAR SLAM error (m)"}};
  std::string header =
      "| Campaign | Length (m) | Duration (s) | WiFi APs per scan / total | "
      "LTE cells per scan / total |";
  std::string rule = "|---|---:|---:|---:|---:|";
  const double length_m = c.gt_length_m > 0.0 ? c.gt_length_m : c.odo_length_m;
  std::string row = "| " + (c.name.empty() ? "-" : c.name) + " | " + Fmt("%.1f", length_m) + " | " +
                    Fmt("%.0f", c.duration_s) + " | " + Fmt("%.1f", c.tx_per_scan[0]) + " / " +
                    Fmt("%.0f", c.tx_total[0]) + " | " + Fmt("%.1f", c.tx_per_scan[1]) + " / " +
                    Fmt("%.0f", c.tx_total[1]) + " |";
  for (const auto& [name, title] : columns) {
    if (!by_name.count(name)) continue;
    header += std::string(" ") + title + " |";
    rule += "---:|";
    const double err = Statistic(by_name[name]->ate.translation_m, o.table_statistic);
    row += " " + Fmt("%.2f", err);
    if (odo && std::string(name) != "odometry") {
      const double base = Statistic(odo->ate.translation_m, o.table_statistic);
      if (base > 0.0) row += " (" + Fmt("%+.0f", 100.0 * (base - err) / base) + " %)";
    }
    row += " |";
  }
  std::string md = header + "\n" + rule + "\n" + row + "\n\n";
  md += "Error: ATE " + o.table_statistic +
        " of positions against ground truth (nearest timestamp within " +
        Fmt("%g", o.max_time_difference_s) + " s, alignment " + o.align +
        "); in parentheses the improvement over odometry. Length: ground-truth path.\n\n";
  md +=
      "| Trajectory | poses | matched | ATE rmse (m) | mean | median | std | min | max | "
      "RPE trans rmse (m) | RPE rot rmse (deg) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|"
      "---:|---:|\n";
  for (const Evaluated& e : results) {
    const ErrorStats& s = e.ate.translation_m;
    md += "| " + e.name + " | " + std::to_string(e.num_poses) + " | " +
          std::to_string(e.ate.num_matched) + " | " + Fmt("%.3f", s.rmse) + " | " +
          Fmt("%.3f", s.mean) + " | " + Fmt("%.3f", s.median) + " | " + Fmt("%.3f", s.std) + " | " +
          Fmt("%.3f", s.min) + " | " + Fmt("%.3f", s.max) + " | " +
          Fmt("%.3f", e.rpe.translation_m.rmse) + " | " +
          Fmt("%.2f", e.rpe.rotation_rad.rmse * 180.0 / kPi) + " |\n";
  }
  md += "\nRPE over " + Fmt("%g", o.rpe_delta) + " " + o.rpe_delta_unit + " pairs.\n";
  if (!results.empty() && !results.front().sessions.empty()) {
    md += "\nSessions within " + Fmt("%g", o.session_within_m) +
          " m of the truth (mean position error after the campaign's alignment):";
    for (const Evaluated& e : results) {
      const SessionShare share = ShareWithin(e.sessions, o.session_within_m);
      md += " " + e.name + " " + std::to_string(share.within) + " / " +
            std::to_string(share.scored) + ";";
    }
    md.back() = '.';
    md += "\n";
  }
  return md;
}

Json SessionsJson(const std::vector<SessionError>& sessions, double within_m) {
  Json list = Json::array();
  for (const SessionError& s : sessions) {
    list.push_back({{"name", s.name},
                    {"num_poses", s.num_poses},
                    {"length_m", s.length_m},
                    {"ate_m", StatsJson(s.ate_m)}});
  }
  const SessionShare share = ShareWithin(sessions, within_m);
  return {
      {"within_m", within_m},
      {"num_scored", share.scored},
      {"num_within", share.within},
      {"share_within", share.scored > 0 ? static_cast<double>(share.within) / share.scored : 0.0},
      {"list", std::move(list)}};
}

// A metric that is not finite would be written as null: an error, never a result.
void RequireFinite(const Evaluated& e, const std::string& path) {
  auto finite = [](const ErrorStats& s) {
    return s.n == 0 || (std::isfinite(s.rmse) && std::isfinite(s.mean) && std::isfinite(s.median) &&
                        std::isfinite(s.max));
  };
  if (!finite(e.ate.translation_m) || !finite(e.ate.rotation_rad) || !finite(e.rpe.translation_m) ||
      !finite(e.rpe.rotation_rad)) {
    throw std::runtime_error(path + ": trajectory error is not finite");
  }
}

}  // namespace

void RunEvaluate(const EvaluateInputs& inputs, const EvaluateOptions& options,
                 const Provenance& provenance, const EvaluateOutputs& outputs) {
  const Trajectory gt = ReadTrajectoryJson(inputs.ground_truth_path);
  if (gt.empty()) throw InputError(inputs.ground_truth_path, 0, "poses: empty");
  const Summary summary = ReadSummary(inputs.campaign_summary_path);
  std::vector<Evaluated> results;
  std::vector<OverlayTrack> tracks;
  for (const std::string& name : TrajectoryNames()) {  // Fixed order, whatever the flag order.
    int count = 0;
    for (const auto& [n, path] : inputs.trajectories) {
      if (n != name) continue;
      if (++count > 1) throw InputError("--trajectory", 0, "name '" + name + "' given twice");
      const Trajectory est = ReadTrajectoryJson(path);
      Evaluated e;
      e.name = name;
      e.num_poses = static_cast<int>(est.size());
      e.ate = ComputeAte(gt, est, options.max_time_difference_s, options.align);
      if (e.ate.num_matched == 0) {
        throw InputError(path, 0, "no pose within max_time_difference_s of a ground-truth pose");
      }
      Trajectory aligned = est;
      for (StampedPose& p : aligned) {
        p.world_from_robot = e.ate.reference_from_estimate * p.world_from_robot;
      }
      e.rpe = ComputeRpe(gt, aligned, options.max_time_difference_s, options.rpe_delta,
                         options.rpe_delta_unit);
      RequireFinite(e, path);
      if (!summary.session_starts_s.empty()) {
        e.sessions = SessionErrors(gt, aligned, summary.session_starts_s, summary.session_names,
                                   options.max_time_difference_s);
      }
      tracks.push_back({name, std::move(aligned)});
      results.push_back(std::move(e));
    }
  }

  if (!outputs.metrics_path.empty()) {
    Json doc = NewDocument("radioslam.metrics", 1, provenance);
    doc["campaign"] = {{"name", summary.name},
                       {"duration_s", summary.duration_s},
                       {"ground_truth_length_m", summary.gt_length_m},
                       {"odometry_length_m", summary.odo_length_m},
                       {"wifi",
                        {{"transmitters_per_scan", summary.tx_per_scan[0]},
                         {"num_transmitters", summary.tx_total[0]}}},
                       {"lte",
                        {{"transmitters_per_scan", summary.tx_per_scan[1]},
                         {"num_transmitters", summary.tx_total[1]}}},
                       {"num_sessions", summary.session_starts_s.size() + 1}};
    doc["align"] = options.align;
    doc["max_time_difference_s"] = options.max_time_difference_s;
    doc["table_statistic"] = options.table_statistic;
    Json list = Json::object();
    const Evaluated* odo = nullptr;
    for (const Evaluated& e : results) {
      if (e.name == "odometry") odo = &e;
    }
    for (const Evaluated& e : results) {
      const Se2& t = e.ate.reference_from_estimate;
      Json j = {{"num_poses", e.num_poses},
                {"num_matched", e.ate.num_matched},
                {"reference_from_estimate", {t.x(), t.y(), t.theta()}},
                {"ate_m", StatsJson(e.ate.translation_m)},
                {"ate_rotation_rad", StatsJson(e.ate.rotation_rad)},
                {"rpe",
                 {{"delta", options.rpe_delta},
                  {"delta_unit", options.rpe_delta_unit},
                  {"num_pairs", e.rpe.num_pairs},
                  {"translation_m", StatsJson(e.rpe.translation_m)},
                  {"rotation_rad", StatsJson(e.rpe.rotation_rad)}}}};
      if (!e.sessions.empty()) j["sessions"] = SessionsJson(e.sessions, options.session_within_m);
      if (odo && &e != odo) {
        const double base = Statistic(odo->ate.translation_m, options.table_statistic);
        const double err = Statistic(e.ate.translation_m, options.table_statistic);
        j["improvement_over_odometry_pct"] = base > 0.0 ? 100.0 * (base - err) / base : 0.0;
      }
      list[e.name] = std::move(j);
    }
    doc["trajectories"] = std::move(list);
    WriteJsonFile(outputs.metrics_path, doc, true);
  }
  if (!outputs.table_path.empty()) {
    WriteTextAtomically(outputs.table_path, TableMarkdown(summary, results, options));
  }
  // The floor plan under the plots, read once.
  const bool session_plot = !outputs.session_plot_path.empty() && !tracks.empty();
  std::vector<Segment> walls;
  if ((!outputs.plot_path.empty() || session_plot) && !inputs.walls_path.empty()) {
    walls = ReadWallsCsv(inputs.walls_path);
  }
  if (!outputs.plot_path.empty()) {
    SaveOverlayPng(outputs.plot_path, gt, tracks, walls,
                   "Trajectories" + (summary.name.empty() ? "" : ": " + summary.name),
                   options.plot_width_px, options.plot_height_px);
  }
  if (session_plot) {
    // The last trajectory of the fixed order: the final estimate of the run.
    const OverlayTrack& last = tracks.back();
    SaveSessionOverlayPng(
        outputs.session_plot_path, gt, last.trajectory, summary.session_starts_s,
        summary.session_names, walls,
        "Sessions of " + last.name + (summary.name.empty() ? "" : ": " + summary.name),
        options.plot_width_px, options.plot_height_px);
  }
}

}  // namespace rs
