#include "pipeline/eval/evaluate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "pipeline/core/error.h"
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

// The optional "sessions" list of a campaign summary: names and start times, increasing.
void ReadSummarySessions(const Json& doc, const std::string& path, CampaignSummary* s) {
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

// The estimate named `name`, or null; InputError when it is given twice.
const EstimateInput* FindTrajectory(const EvaluateInputs& inputs, const std::string& name) {
  const EstimateInput* found = nullptr;
  for (const EstimateInput& t : inputs.trajectories) {
    if (t.name != name) continue;
    if (found) throw InputError("--trajectory", 0, "name '" + name + "' given twice");
    found = &t;
  }
  return found;
}

// A metric that is not finite would be written as null: an error, never a result.
void RequireFinite(const TrajectoryEvaluation& e, const std::string& source) {
  auto finite = [](const ErrorStats& s) {
    return s.n == 0 || (std::isfinite(s.rmse) && std::isfinite(s.mean) && std::isfinite(s.median) &&
                        std::isfinite(s.max));
  };
  if (!finite(e.ate.translation_m) || !finite(e.ate.rotation_rad) || !finite(e.rpe.translation_m) ||
      !finite(e.rpe.rotation_rad)) {
    throw std::runtime_error(source + ": trajectory error is not finite");
  }
}

// ATE (with the alignment), then RPE and the per-session errors of the aligned estimate.
TrajectoryEvaluation Evaluate(const Trajectory& gt, const CampaignSummary& summary,
                              const EstimateInput& est, const EvaluateOptions& options) {
  TrajectoryEvaluation e;
  e.name = est.name;
  e.num_poses = static_cast<int>(est.trajectory.size());
  e.ate = ComputeAte(gt, est.trajectory, options.max_time_difference_s, options.align);
  if (e.ate.num_matched == 0) {
    throw InputError(est.source, 0, "no pose within max_time_difference_s of a ground-truth pose");
  }
  e.aligned = est.trajectory;
  for (StampedPose& p : e.aligned) {
    p.world_from_robot = e.ate.reference_from_estimate * p.world_from_robot;
  }
  e.rpe = ComputeRpe(gt, e.aligned, options.max_time_difference_s, options.rpe_delta,
                     options.rpe_delta_unit);
  RequireFinite(e, est.source);
  if (!summary.session_starts_s.empty()) {
    e.sessions = SessionErrors(gt, e.aligned, summary.session_starts_s, summary.session_names,
                               options.max_time_difference_s);
  }
  return e;
}

const TrajectoryEvaluation* Find(const EvaluateResult& r, const std::string& name) {
  for (const TrajectoryEvaluation& e : r.trajectories) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

// The campaign row of the table (Table I of the paper) with one column per trajectory.
std::string CampaignTable(const EvaluateResult& r, const EvaluateOptions& o) {
  const CampaignSummary& c = r.summary;
  const TrajectoryEvaluation* odo = Find(r, "odometry");
  const std::pair<const char*, const char*> columns[5] = {{"odometry", "Odometry error (m)"},
                                                          {"wifi", "WiFi SLAM error (m)"},
                                                          {"lte", "LTE SLAM error (m)"},
                                                          {"fused", "WiFi+LTE SLAM error (m)"},
                                                          {"lidar", "Radio+LiDAR SLAM error (m)"}};
  std::string header =
      "| Campaign | Length (m) | Duration (s) | WiFi APs per scan / total | "
      "LTE cells per scan / total |";
  std::string rule = "|---|---:|---:|---:|---:|";
  const double length_m =
      c.ground_truth_length_m > 0.0 ? c.ground_truth_length_m : c.odometry_length_m;
  std::string row = "| " + (c.name.empty() ? "-" : c.name) + " | " + Fmt("%.1f", length_m) + " | " +
                    Fmt("%.0f", c.duration_s) + " | " + Fmt("%.1f", c.transmitters_per_scan[0]) +
                    " / " + Fmt("%.0f", c.num_transmitters[0]) + " | " +
                    Fmt("%.1f", c.transmitters_per_scan[1]) + " / " +
                    Fmt("%.0f", c.num_transmitters[1]) + " |";
  for (const auto& [name, title] : columns) {
    const TrajectoryEvaluation* e = Find(r, name);
    if (!e) continue;
    header += std::string(" ") + title + " |";
    rule += "---:|";
    const double err = Statistic(e->ate.translation_m, o.table_statistic);
    row += " " + Fmt("%.2f", err);
    if (odo && std::string(name) != "odometry") {
      const double base = Statistic(odo->ate.translation_m, o.table_statistic);
      if (base > 0.0) row += " (" + Fmt("%+.0f", 100.0 * (base - err) / base) + " %)";
    }
    row += " |";
  }
  return header + "\n" + rule + "\n" + row + "\n\n";
}

// One row per trajectory: every ATE statistic and the RPE.
std::string TrajectoryRows(const EvaluateResult& r) {
  std::string md =
      "| Trajectory | poses | matched | ATE rmse (m) | mean | median | std | min | max | "
      "RPE trans rmse (m) | RPE rot rmse (deg) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|"
      "---:|---:|\n";
  for (const TrajectoryEvaluation& e : r.trajectories) {
    const ErrorStats& s = e.ate.translation_m;
    md += "| " + e.name + " | " + std::to_string(e.num_poses) + " | " +
          std::to_string(e.ate.num_matched) + " | " + Fmt("%.3f", s.rmse) + " | " +
          Fmt("%.3f", s.mean) + " | " + Fmt("%.3f", s.median) + " | " + Fmt("%.3f", s.std) + " | " +
          Fmt("%.3f", s.min) + " | " + Fmt("%.3f", s.max) + " | " +
          Fmt("%.3f", e.rpe.translation_m.rmse) + " | " +
          Fmt("%.2f", e.rpe.rotation_rad.rmse * 180.0 / kPi) + " |\n";
  }
  return md;
}

// "Sessions within ... : name within / scored; ..." ("" for a single-session campaign).
std::string SessionShareLine(const EvaluateResult& r, const EvaluateOptions& o) {
  if (r.trajectories.empty() || r.trajectories.front().sessions.empty()) return "";
  std::string md = "\nSessions within " + Fmt("%g", o.session_within_m) +
                   " m of the truth (mean position error after the campaign's alignment):";
  for (const TrajectoryEvaluation& e : r.trajectories) {
    const SessionShare share = ShareWithin(e.sessions, o.session_within_m);
    md += " " + e.name + " " + std::to_string(share.within) + " / " + std::to_string(share.scored) +
          ";";
  }
  md.back() = '.';
  return md + "\n";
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

Json CampaignJson(const CampaignSummary& s) {
  return {{"name", s.name},
          {"duration_s", s.duration_s},
          {"ground_truth_length_m", s.ground_truth_length_m},
          {"odometry_length_m", s.odometry_length_m},
          {"wifi",
           {{"transmitters_per_scan", s.transmitters_per_scan[0]},
            {"num_transmitters", s.num_transmitters[0]}}},
          {"lte",
           {{"transmitters_per_scan", s.transmitters_per_scan[1]},
            {"num_transmitters", s.num_transmitters[1]}}},
          {"num_sessions", s.session_starts_s.size() + 1}};
}

// One trajectory's entry of metrics.json (`odo`: the odometry's, for the improvement; may be
// null or `e` itself).
Json TrajectoryJson(const TrajectoryEvaluation& e, const TrajectoryEvaluation* odo,
                    const EvaluateOptions& options) {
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
  return j;
}

}  // namespace

CampaignSummary ReadCampaignSummary(const std::string& path) {
  const Json doc = ReadJsonFile(path);
  CheckSchema(doc, path, "radioslam.campaign_summary", 1);
  CampaignSummary s;
  s.name = doc.contains("name") && doc["name"].is_string() ? doc["name"].get<std::string>() : "";
  s.duration_s = GetNumber(doc, "duration_s", path, "");
  s.ground_truth_length_m = GetNumber(doc, "ground_truth_length_m", path, "");
  s.odometry_length_m = GetNumber(doc, "odometry_length_m", path, "");
  const char* techs[2] = {"wifi", "lte"};
  for (int k = 0; k < 2; ++k) {
    if (!doc.contains(techs[k]) || !doc[techs[k]].is_object()) {
      throw InputError(path, 0, std::string(techs[k]) + ": missing object");
    }
    s.transmitters_per_scan[k] = GetNumber(doc[techs[k]], "transmitters_per_scan", path, techs[k]);
    s.num_transmitters[k] = GetNumber(doc[techs[k]], "num_transmitters", path, techs[k]);
  }
  ReadSummarySessions(doc, path, &s);
  return s;
}

EvaluateResult RunEvaluate(const EvaluateInputs& inputs, const EvaluateOptions& options) {
  if (inputs.ground_truth.empty()) throw InputError(inputs.ground_truth_source, 0, "poses: empty");
  EvaluateResult result;
  result.summary = inputs.summary;
  for (const std::string& name : TrajectoryNames()) {  // Fixed order, whatever the input order.
    const EstimateInput* est = FindTrajectory(inputs, name);
    if (est)
      result.trajectories.push_back(Evaluate(inputs.ground_truth, inputs.summary, *est, options));
  }
  return result;
}

Json MetricsJson(const EvaluateResult& result, const EvaluateOptions& options,
                 const Provenance& provenance) {
  Json doc = NewDocument("radioslam.metrics", 1, provenance);
  doc["campaign"] = CampaignJson(result.summary);
  doc["align"] = options.align;
  doc["max_time_difference_s"] = options.max_time_difference_s;
  doc["table_statistic"] = options.table_statistic;
  const TrajectoryEvaluation* odo = Find(result, "odometry");
  Json list = Json::object();
  for (const TrajectoryEvaluation& e : result.trajectories) {
    list[e.name] = TrajectoryJson(e, odo, options);
  }
  doc["trajectories"] = std::move(list);
  return doc;
}

std::string TableMarkdown(const EvaluateResult& result, const EvaluateOptions& o) {
  std::string md = CampaignTable(result, o);
  md += "Error: ATE " + o.table_statistic +
        " of positions against ground truth (nearest timestamp within " +
        Fmt("%g", o.max_time_difference_s) + " s, alignment " + o.align +
        "); in parentheses the improvement over odometry. Length: ground-truth path.\n\n";
  md += TrajectoryRows(result);
  md += "\nRPE over " + Fmt("%g", o.rpe_delta) + " " + o.rpe_delta_unit + " pairs.\n";
  return md + SessionShareLine(result, o);
}

std::vector<OverlayTrack> OverlayTracks(const EvaluateResult& result) {
  std::vector<OverlayTrack> tracks;
  for (const TrajectoryEvaluation& e : result.trajectories) tracks.push_back({e.name, e.aligned});
  return tracks;
}

}  // namespace rs
