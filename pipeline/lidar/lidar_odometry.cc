#include "pipeline/lidar/lidar_odometry.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "pipeline/core/progress.h"
#include "pipeline/core/trajectory.h"

namespace rs {

void FallbackOdometryNoise::Visit(FieldVisitor& v) {
  v.Field("sigma_xy_base_m", &sigma_xy_base_m, "translation std at zero motion (m)");
  v.Field("sigma_xy_per_m", &sigma_xy_per_m, "added translation std per metre (m/m)");
  v.Field("sigma_theta_base_rad", &sigma_theta_base_rad, "rotation std at zero motion (rad)");
  v.Field("sigma_theta_per_rad", &sigma_theta_per_rad, "added rotation std per radian turned");
  v.Field("sigma_theta_per_m", &sigma_theta_per_m, "added rotation std per metre (rad/m)");
}

void FallbackOdometryNoise::Check() const {
  Require(sigma_xy_base_m > 0.0, "sigma_xy_base_m", "must be > 0");
  Require(sigma_xy_per_m >= 0.0, "sigma_xy_per_m", "must be >= 0");
  Require(sigma_theta_base_rad > 0.0, "sigma_theta_base_rad", "must be > 0");
  Require(sigma_theta_per_rad >= 0.0, "sigma_theta_per_rad", "must be >= 0");
  Require(sigma_theta_per_m >= 0.0, "sigma_theta_per_m", "must be >= 0");
}

Eigen::Matrix3d OdometryInformation(const Se2& i_from_j, const FallbackOdometryNoise& n) {
  const double d_m = i_from_j.translation().norm();
  const double turn_rad = std::abs(i_from_j.theta());
  const double s_xy = n.sigma_xy_base_m + n.sigma_xy_per_m * d_m;
  const double s_th =
      n.sigma_theta_base_rad + n.sigma_theta_per_rad * turn_rad + n.sigma_theta_per_m * d_m;
  return Eigen::Vector3d(1.0 / (s_xy * s_xy), 1.0 / (s_xy * s_xy), 1.0 / (s_th * s_th))
      .asDiagonal();
}

void LidarOdometryOptions::Visit(FieldVisitor& v) {
  VisitGroup(v, "scan_prep",
             "scan preparation (recorded in keyframes.json for the later LiDAR stages)",
             &scan_prep);
  VisitGroup(v, "keyframes", "keyframe selection", &keyframes);
  VisitGroup(v, "icp", "point-to-line ICP between consecutive keyframes", &icp);
  v.Field("max_fitness_m2", &max_fitness_m2,
          "accept: fitness below this (m^2) (paper: 0.1); else submap, then odometry fallback");
  v.Field("min_matched_ratio", &min_matched_ratio,
          "poor match below this share of the average point count matched");
  v.Field("max_odometry_deviation_m", &max_odometry_deviation_m,
          "poor match if it departs from odometry by more (m)");
  v.Field("max_odometry_deviation_rad", &max_odometry_deviation_rad,
          "poor match if it departs from odometry by more (rad)");
  v.Field("submap_keyframes", &submap_keyframes,
          "a failed pair is retried against a submap of this many recent keyframes (0 = off)");
  v.Field("local_map_keyframes", &local_map_keyframes,
          "register each keyframe first against this many recent keyframes (0 = off)");
  VisitGroup(v, "fallback_search", "correlative search against the submap, around odometry",
             &fallback_search);
  VisitGroup(v, "fallback_odometry_noise",
             "odometry-fallback constraint covariance: std growing linearly with the step",
             &fallback_odometry_noise);
  v.Field("skip_hops", &skip_hops,
          "also register keyframe n against n - h for each h (>= 2; source icp-skip)");
  v.Field("skip_max_deviation_m", &skip_max_deviation_m,
          "reject a skip edge departing from the composed chain by more (m)");
  v.Field("skip_max_deviation_rad", &skip_max_deviation_rad,
          "reject a skip edge departing from the composed chain by more (rad)");
  v.Field("skip_fallback_max_deviation_m", &skip_fallback_max_deviation_m,
          "same bound for a skip edge spanning an odometry fallback (m)");
  v.Field("skip_fallback_max_deviation_rad", &skip_fallback_max_deviation_rad,
          "same bound for a skip edge spanning an odometry fallback (rad)");
}

void LidarOdometryOptions::Check() const {
  CheckGroup("scan_prep", scan_prep);
  CheckGroup("keyframes", keyframes);
  CheckGroup("icp", icp);
  CheckGroup("fallback_odometry_noise", fallback_odometry_noise);
  CheckGroup("fallback_search", fallback_search);
  Require(submap_keyframes >= 0, "submap_keyframes", "must be >= 0");
  Require(local_map_keyframes >= 0, "local_map_keyframes", "must be >= 0");
  Require(max_fitness_m2 > 0.0, "max_fitness_m2", "must be > 0");
  Require(min_matched_ratio >= 0.0 && min_matched_ratio <= 1.0, "min_matched_ratio",
          "must be in [0, 1]");
  Require(max_odometry_deviation_m > 0.0, "max_odometry_deviation_m", "must be > 0");
  Require(max_odometry_deviation_rad > 0.0, "max_odometry_deviation_rad", "must be > 0");
  Require(skip_max_deviation_m > 0.0, "skip_max_deviation_m", "must be > 0");
  Require(skip_max_deviation_rad > 0.0, "skip_max_deviation_rad", "must be > 0");
  Require(skip_fallback_max_deviation_m >= skip_max_deviation_m, "skip_fallback_max_deviation_m",
          "must be >= skip_max_deviation_m");
  Require(skip_fallback_max_deviation_rad >= skip_max_deviation_rad,
          "skip_fallback_max_deviation_rad", "must be >= skip_max_deviation_rad");
  for (double h : skip_hops) {
    Require(h >= 2 && h == std::floor(h), "skip_hops", "every hop must be an integer >= 2");
  }
}

namespace {

// The paper's rule (AcceptMatch) plus the bound on the departure from the guess.
bool Accept(const IcpResult& icp, size_t num_target, size_t num_source, const Se2& guess,
            const LidarOdometryOptions& options) {
  const Se2 deviation = Between(guess, icp.target_from_source);
  return AcceptMatch(icp, num_target, num_source, options.max_fitness_m2,
                     options.min_matched_ratio) &&
         deviation.translation().norm() <= options.max_odometry_deviation_m &&
         std::abs(deviation.theta()) <= options.max_odometry_deviation_rad;
}

// An SE2 constraint a_from_b from a fit, with its information and attributes.
Constraint FitConstraint(const ScanPoints& scan_a, const ScanPoints& scan_b, const IcpResult& icp,
                         double avg_points) {
  Constraint c;
  c.type = Constraint::Type::kSe2;
  c.t_i_s = scan_a.t_s;
  c.t_j_s = scan_b.t_s;
  c.attributes = {{"fitness", icp.fitness_m2},
                  {"inliers", icp.num_matched},
                  {"avg_points", avg_points},
                  {"iterations", icp.iterations}};
  c.i_from_j = icp.target_from_source;
  c.information = icp.information;
  return c;
}

// Registers scan b against scan a from `guess` into *c; false when the match fails the
// acceptance rules.
bool RegisterPair(const ScanPoints& scan_a, const PreparedScan& a, const ScanPoints& scan_b,
                  const PreparedScan& b, const Se2& guess, const LidarOdometryOptions& options,
                  Constraint* c, double* fitness_m2) {
  const IcpResult icp = MatchScans(a.p_in_robot, b.p_in_robot, guess, options.icp);
  *c = FitConstraint(scan_a, scan_b, icp, 0.5 * (a.p_in_robot.size() + b.p_in_robot.size()));
  *fitness_m2 = icp.fitness_m2;
  return Accept(icp, a.p_in_robot.size(), b.p_in_robot.size(), guess, options);
}

// Fallback of a failed consecutive pair (keyframes n - 1, n): keyframe n registered against
// the submap of keyframes first .. n - 1 in the frame of n - 1, placed by the chain so far
// (chain[m] = keyframe 0 from keyframe m), by ICP from `guess`, then (search) from each
// correlative seed.
// The rule counts the source twice (the submap is larger by design). Returns 0 (failed), 1 (ICP) or
// 2 (correlative seed).
int RegisterSubmap(const std::vector<ScanPoints>& scans, const std::vector<PreparedScan>& prepared,
                   const std::vector<int>& selected, const std::vector<Se2>& chain, size_t first,
                   size_t n, const Se2& guess, const LidarOdometryOptions& options, bool search,
                   Constraint* c) {
  std::vector<Eigen::Vector2d> submap;
  for (size_t m = first; m < n; ++m) {
    const Se2 last_from_m = Between(chain[n - 1], chain[m]);
    for (const Eigen::Vector2d& p : prepared[selected[m]].p_in_robot) {
      submap.push_back(last_from_m * p);
    }
  }
  IcpOptions icp_options = options.icp;
  icp_options.scan_order_normals = false;  // Several scans: k-NN normals.
  const IcpTarget target(submap, icp_options);
  const std::vector<Eigen::Vector2d>& source = prepared[selected[n]].p_in_robot;
  const ScanPoints& scan_a = scans[selected[n - 1]];
  const ScanPoints& scan_b = scans[selected[n]];
  auto attempt = [&](const Se2& seed) {
    const IcpResult icp = target.Align(source, seed);
    if (!Accept(icp, source.size(), source.size(), guess, options)) return false;
    *c = FitConstraint(scan_a, scan_b, icp, static_cast<double>(source.size()));
    return true;
  };
  if (attempt(guess)) return 1;
  if (!search) return 0;
  for (const CorrelativeMatch& seed :
       CorrelativeSearch(submap, source, guess, options.fallback_search)) {
    if (attempt(seed.target_from_source)) return 2;
  }
  return 0;
}

// Appends the skip edges n - h -> n (options.skip_hops), seeded by the chain composed from
// the consecutive constraints already in result->constraints.
void AddSkipEdges(const std::vector<ScanPoints>& scans, const std::vector<PreparedScan>& prepared,
                  const std::vector<int>& selected, const std::vector<int>& session,
                  const LidarOdometryOptions& options, LidarOdometryResult* result) {
  std::vector<Se2> chain(selected.size());         // chain[n] = keyframe 0 from keyframe n.
  std::vector<int> fallbacks(selected.size(), 0);  // Odometry fallbacks in the chain up to n.
  for (size_t n = 1; n < selected.size(); ++n) {
    chain[n] = chain[n - 1] * result->constraints[n - 1].i_from_j;
    fallbacks[n] = fallbacks[n - 1] + (result->constraints[n - 1].source == "icp" ? 0 : 1);
  }
  Progress progress("rs-lidar-odometry: skip edges", selected.size());
  for (size_t n = 1; n < selected.size(); ++n) {
    for (double hop : options.skip_hops) {
      const int h = static_cast<int>(hop);
      if (static_cast<size_t>(h) > n || session[n - h] != session[n]) continue;
      const int a = selected[n - h], b = selected[n];
      const Se2 guess = Between(chain[n - h], chain[n]);
      Constraint c;
      double fitness_m2 = 0.0;
      const bool good = RegisterPair(scans[a], prepared[a], scans[b], prepared[b], guess, options,
                                     &c, &fitness_m2);
      const Se2 deviation = Between(guess, c.i_from_j);
      const bool spans_fallback = fallbacks[n] > fallbacks[n - h];
      const double max_m =
          spans_fallback ? options.skip_fallback_max_deviation_m : options.skip_max_deviation_m;
      const double max_rad =
          spans_fallback ? options.skip_fallback_max_deviation_rad : options.skip_max_deviation_rad;
      if (!good || deviation.translation().norm() > max_m ||
          std::abs(deviation.theta()) > max_rad) {
        ++result->num_skip_rejected;
        continue;
      }
      c.source = "icp-skip";
      c.attributes.push_back({"hop", static_cast<double>(h)});
      result->constraints.push_back(std::move(c));
      ++result->num_skip;
    }
    progress.Update(n + 1);
  }
  progress.Done();
}

}  // namespace

LidarOdometryResult RunLidarOdometry(const std::vector<ScanPoints>& scans,
                                     const Trajectory& odometry,
                                     const LidarOdometryOptions& options,
                                     const std::vector<double>& session_starts_s) {
  LidarOdometryResult result;
  std::vector<double> times_s(scans.size());
  std::vector<Se2> odom(scans.size());
  std::vector<bool> usable(scans.size(), false);
  std::vector<PreparedScan> prepared(scans.size());
  for (size_t k = 0; k < scans.size(); ++k) {
    times_s[k] = scans[k].t_s;
    // Never across a session start: a scan between two sessions has no odometry pose.
    const std::optional<Se2> pose = PoseInSessions(odometry, scans[k].t_s, session_starts_s);
    if (!pose) continue;
    odom[k] = *pose;
    prepared[k] = PrepareScan(scans[k], options.scan_prep);
    usable[k] = static_cast<int>(prepared[k].p_in_robot.size()) >= options.scan_prep.min_points;
  }
  for (bool u : usable) result.num_scans_unused += u ? 0 : 1;
  const std::vector<int> selected = SelectKeyframes(times_s, odom, usable, options.keyframes);
  for (int k : selected) {
    result.keyframes.push_back({scans[k].t_s, k, static_cast<int>(prepared[k].p_in_robot.size())});
  }

  // Per keyframe, its session; session_first[n]: the session's first keyframe.
  std::vector<int> session(selected.size(), 0);
  std::vector<size_t> session_first(selected.size(), 0);
  for (size_t n = 0; n < selected.size(); ++n) {
    session[n] = SessionOf(session_starts_s, scans[selected[n]].t_s);
    session_first[n] = n > 0 && session[n] == session[n - 1] ? session_first[n - 1] : n;
  }

  Progress progress("rs-lidar-odometry: ICP", selected.size());
  double fitness_sum = 0.0;
  std::vector<Se2> chain(selected.size());  // chain[n] = keyframe 0 from keyframe n.
  for (size_t n = 1; n < selected.size(); ++n) {
    const int a = selected[n - 1], b = selected[n];
    const Se2 guess = Between(odom[a], odom[b]);
    Constraint c;
    if (session_first[n] == n) {
      // A session start: the motion from keyframe n - 1 is unknown. A placeholder keeps one
      // entry per consecutive pair (the chain indexing); it is removed before returning.
      c.source = "session-start";
      c.i_from_j = guess;
      chain[n] = chain[n - 1] * guess;
      result.constraints.push_back(std::move(c));
      ++result.num_session_starts;
      progress.Update(n + 1);
      continue;
    }
    double fitness_m2 = 0.0;
    const size_t local_first = std::max(
        session_first[n],
        n > static_cast<size_t>(options.local_map_keyframes) ? n - options.local_map_keyframes : 0);
    const bool local_ok = options.local_map_keyframes > 0 && local_first + 1 < n &&
                          RegisterSubmap(scans, prepared, selected, chain, local_first, n, guess,
                                         options, false, &c) > 0;
    bool pair_ok = local_ok;
    if (local_ok) {
      c.attributes.push_back({"local_map", 1.0});
      fitness_m2 = c.attributes[0].second;
      ++result.num_local_map;
    } else {
      pair_ok = RegisterPair(scans[a], prepared[a], scans[b], prepared[b], guess, options, &c,
                             &fitness_m2);
      if (!(fitness_m2 < options.max_fitness_m2)) ++result.num_rejected_fitness;
    }
    int submap = 0;
    // The submap is only as good as the chain that placed it: the keyframes joined to n - 1
    // by ICP, at most submap_keyframes of them, and at least two.
    size_t first = n - 1;
    while (first > session_first[n] && n - first < static_cast<size_t>(options.submap_keyframes) &&
           result.constraints[first - 1].source == "icp") {
      --first;
    }
    if (!pair_ok && first + 1 < n) {
      submap = RegisterSubmap(scans, prepared, selected, chain, first, n, guess, options, true, &c);
      if (submap > 0) {
        c.attributes.push_back({"submap", static_cast<double>(submap)});
        fitness_m2 = c.attributes[0].second;
        (submap == 1 ? result.num_submap : result.num_correlative) += 1;
      }
    }
    if (pair_ok || submap > 0) {
      c.source = "icp";
      ++result.num_icp;
      fitness_sum += fitness_m2;
    } else {
      c.source = "odometry-fallback";
      c.i_from_j = guess;
      c.information = OdometryInformation(guess, options.fallback_odometry_noise);
      // A failed match may have no inliers (fitness 0/0): its non-finite attributes go.
      c.attributes.erase(std::remove_if(c.attributes.begin(), c.attributes.end(),
                                        [](const auto& kv) { return !std::isfinite(kv.second); }),
                         c.attributes.end());
      ++result.num_fallback;
    }
    chain[n] = chain[n - 1] * c.i_from_j;
    result.constraints.push_back(std::move(c));
    progress.Update(n + 1);
  }
  progress.Done();
  result.mean_fitness_m2 = result.num_icp > 0 ? fitness_sum / result.num_icp : 0.0;

  AddSkipEdges(scans, prepared, selected, session, options, &result);
  result.constraints.erase(
      std::remove_if(result.constraints.begin(), result.constraints.end(),
                     [](const Constraint& c) { return c.source == "session-start"; }),
      result.constraints.end());
  return result;
}

std::string LidarOdometryStatsJson(const LidarOdometryResult& r) {
  std::ostringstream out;
  out.precision(17);
  out << "{\"statistics\": {\"num_keyframes\": " << r.keyframes.size()
      << ", \"num_icp\": " << r.num_icp << ", \"num_fallback\": " << r.num_fallback
      << ", \"num_session_starts\": " << r.num_session_starts
      << ", \"num_local_map\": " << r.num_local_map << ", \"num_submap\": " << r.num_submap
      << ", \"num_correlative\": " << r.num_correlative
      << ", \"num_rejected_fitness\": " << r.num_rejected_fitness
      << ", \"num_skip\": " << r.num_skip << ", \"num_skip_rejected\": " << r.num_skip_rejected
      << ", \"num_scans_unused\": " << r.num_scans_unused
      << ", \"mean_fitness_m2\": " << r.mean_fitness_m2 << "}}";
  return out.str();
}

}  // namespace rs
