#include "pipeline/pdr/ilc_campaign.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "pipeline/core/align.h"
#include "pipeline/core/trajectory.h"

namespace rs {
namespace {

// Pairs (estimate position, interpolated waypoint position) at the estimate's times.
void CollectPairs(const Trajectory& odometry, const std::vector<Waypoint>& waypoints,
                  std::vector<Eigen::Vector2d>* estimate, std::vector<Eigen::Vector2d>* truth) {
  for (const StampedPose& p : odometry) {
    Eigen::Vector2d p_true;
    if (!WaypointPositionAt(waypoints, p.t_s, &p_true)) continue;
    estimate->push_back(p.world_from_robot.translation());
    truth->push_back(p_true);
  }
}

PdrError ErrorOf(const std::vector<Eigen::Vector2d>& estimate,
                 const std::vector<Eigen::Vector2d>& truth) {
  PdrError e;
  const Se2 truth_from_estimate = AlignSe2(estimate, truth);
  double sum = 0.0, sum2 = 0.0;
  for (size_t i = 0; i < estimate.size(); ++i) {
    const double d = (truth_from_estimate * estimate[i] - truth[i]).norm();
    sum += d;
    sum2 += d * d;
    e.max_m = std::max(e.max_m, d);
  }
  e.num_poses = static_cast<int>(estimate.size());
  if (!estimate.empty()) {
    e.mean_m = sum / estimate.size();
    e.rmse_m = std::sqrt(sum2 / estimate.size());
  }
  return e;
}

double WaypointLength(const std::vector<Waypoint>& waypoints) {
  double length_m = 0.0;
  for (size_t i = 1; i < waypoints.size(); ++i) {
    length_m += (waypoints[i].p_in_world - waypoints[i - 1].p_in_world).norm();
  }
  return length_m;
}

// Ground truth of one trace, see the header.
void AppendGroundTruth(const std::vector<Waypoint>& waypoints, const Trajectory& odometry,
                       Trajectory* truth) {
  if (waypoints.empty()) return;
  std::vector<double> times;
  for (const Waypoint& w : waypoints) times.push_back(w.t_s);
  for (const StampedPose& p : odometry) {
    if (p.t_s >= waypoints.front().t_s && p.t_s <= waypoints.back().t_s) times.push_back(p.t_s);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  double heading_rad = 0.0;
  for (size_t i = 1; i < waypoints.size(); ++i) {  // Initial heading: first moving segment.
    const Eigen::Vector2d d = waypoints[i].p_in_world - waypoints[i - 1].p_in_world;
    if (d.norm() > 1e-6) {
      heading_rad = std::atan2(d.y(), d.x());
      break;
    }
  }
  size_t seg = 0;
  for (double t_s : times) {
    while (seg + 1 < waypoints.size() && waypoints[seg + 1].t_s <= t_s) ++seg;
    if (seg + 1 < waypoints.size()) {
      const Eigen::Vector2d d = waypoints[seg + 1].p_in_world - waypoints[seg].p_in_world;
      if (d.norm() > 1e-6) heading_rad = std::atan2(d.y(), d.x());
    }
    Eigen::Vector2d p;
    WaypointPositionAt(waypoints, t_s, &p);
    if (!truth->empty() && !(t_s > truth->back().t_s)) continue;
    truth->push_back({t_s, Se2(p, heading_rad)});
  }
}

}  // namespace

void IlcCampaignOptions::Visit(FieldVisitor& v) {
  v.Field("anchor", &anchor, "trace odometry placement: chain | first_waypoint");
  VisitGroup(v, "pdr", "pedestrian dead reckoning", &pdr);
}

void IlcCampaignOptions::Check() const {
  Require(anchor == "chain" || anchor == "first_waypoint", "anchor",
          "must be 'chain' or 'first_waypoint'");
  CheckGroup("pdr", pdr);
}

void ParseStageOptions::Visit(FieldVisitor& v) {
  read.Visit(v, [this](FieldVisitor& group) { ilc20.Visit(group); });
}

void ParseStageOptions::Check() const {
  read.Check();
  CheckGroup("ilc20", ilc20);
}

PdrError TracePdrError(const Trajectory& odometry, const std::vector<Waypoint>& waypoints) {
  std::vector<Eigen::Vector2d> estimate, truth;
  CollectPairs(odometry, waypoints, &estimate, &truth);
  PdrError e = ErrorOf(estimate, truth);
  e.length_m = PathLength(odometry);
  e.truth_length_m = WaypointLength(waypoints);
  return e;
}

IlcCampaign BuildIlcCampaign(const std::vector<Ilc20Trace>& traces, const std::string& name,
                             const IlcCampaignOptions& options) {
  IlcCampaign out;
  out.campaign.name = name;
  for (const Ilc20Trace& t : traces) out.pdr.push_back(RunPdr(t, options.pdr));
  // first_waypoint: one rotation floor_from_enu for all traces, fitted to the waypoints.
  double floor_from_enu_rad = 0.0;
  if (options.anchor == "first_waypoint") {
    double sin_sum = 0.0, cos_sum = 0.0;
    for (size_t k = 0; k < traces.size(); ++k) {
      std::vector<Eigen::Vector2d> estimate, truth;
      CollectPairs(out.pdr[k].trajectory, traces[k].waypoints, &estimate, &truth);
      if (estimate.size() < 2) continue;
      // Centre on the first pair: the anchor.
      for (size_t i = 1; i < estimate.size(); ++i) {
        const Eigen::Vector2d e = estimate[i] - estimate[0], w = truth[i] - truth[0];
        cos_sum += e.dot(w);
        sin_sum += e.x() * w.y() - e.y() * w.x();
      }
    }
    floor_from_enu_rad = std::atan2(sin_sum, cos_sum);
  }
  const Se2 floor_from_enu(0.0, 0.0, floor_from_enu_rad);
  Eigen::Vector2d chain_end = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < traces.size(); ++k) {
    const Trajectory& raw = out.pdr[k].trajectory;
    Trajectory segment;
    if (!raw.empty()) {
      Se2 world_from_enu;
      if (options.anchor == "chain") {
        world_from_enu = Se2(chain_end, 0.0);
      } else {
        Eigen::Vector2d start = chain_end;
        if (!traces[k].waypoints.empty()) start = traces[k].waypoints.front().p_in_world;
        const Eigen::Vector2d raw_start = raw.front().world_from_robot.translation();
        world_from_enu = Se2(start - floor_from_enu.rotation() * raw_start, floor_from_enu_rad);
      }
      for (const StampedPose& p : raw) {
        if (!out.campaign.odometry.empty() && !(p.t_s > out.campaign.odometry.back().t_s)) continue;
        segment.push_back({p.t_s, world_from_enu * p.world_from_robot});
        // The step from the previous trace's last pose to this trace's first was not walked
        // with PDR: a new odometry segment.
        if (segment.size() == 1 && !out.campaign.odometry.empty()) {
          out.campaign.odometry_segment_starts_s.push_back(p.t_s);
        }
        // Each trace is a session, named by its file.
        if (segment.size() == 1) out.campaign.session_names.push_back(traces[k].name);
        out.campaign.odometry.push_back(segment.back());
      }
      if (!segment.empty()) chain_end = segment.back().world_from_robot.translation();
    }
    AppendGroundTruth(traces[k].waypoints, segment, &out.campaign.ground_truth);
    out.odometry_per_trace.push_back(std::move(segment));
    for (const RadioScan& s : traces[k].wifi) out.campaign.radio.push_back(s);
  }
  std::stable_sort(out.campaign.radio.begin(), out.campaign.radio.end(),
                   [](const RadioScan& a, const RadioScan& b) { return a.t_s < b.t_s; });
  return out;
}

PdrError CampaignPdrError(const IlcCampaign& ilc, const std::vector<Ilc20Trace>& traces) {
  std::vector<Eigen::Vector2d> estimate, truth;
  PdrError e;
  for (size_t k = 0; k < traces.size() && k < ilc.odometry_per_trace.size(); ++k) {
    CollectPairs(ilc.odometry_per_trace[k], traces[k].waypoints, &estimate, &truth);
    e.truth_length_m += WaypointLength(traces[k].waypoints);
  }
  const double truth_length_m = e.truth_length_m;
  e = ErrorOf(estimate, truth);
  e.length_m = PathLength(ilc.campaign.odometry);
  e.truth_length_m = truth_length_m;
  return e;
}

Campaign LoadIlcCampaign(const std::string& input, const ParseStageOptions& options,
                         ParseCounts* counts) {
  const std::vector<Ilc20Trace> traces = ReadIlc20Floor(input, options.read.ilc20);
  if (counts != nullptr) {
    for (const Ilc20Trace& t : traces) {
      for (const auto& [key, n] : t.counts) (*counts)["ilc20." + key] += n;
    }
    (*counts)["ilc20.traces"] = static_cast<long long>(traces.size());
  }
  std::string name = std::filesystem::path(input).filename().string();
  if (name.empty() || name == "path_data_files") {
    name = std::filesystem::path(input).parent_path().filename().string();
  }
  IlcCampaign ilc = BuildIlcCampaign(traces, name, options.ilc20);
  if (counts != nullptr) {
    size_t steps = 0;
    for (const PdrResult& r : ilc.pdr) steps += r.steps.size();
    (*counts)["pdr.steps"] = static_cast<long long>(steps);
  }
  FinishCampaign(input, options.read, &ilc.campaign, counts);
  return std::move(ilc.campaign);
}

}  // namespace rs
