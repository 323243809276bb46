// ICP odometry chain between keyframes (the Radio+LiDAR SLAM front end): each keyframe is
// registered, with odometry as the initial guess, against a local map of the last keyframes
// placed by the chain, else against the previous keyframe, else against a submap with a
// correlative search; each result becomes an SE2 constraint from the previous keyframe (source
// "icp") with information from the fit, or, when every match is poor, the odometry relative
// pose (source "odometry-fallback") with motion-model information.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"
#include "pipeline/lidar/correlative.h"
#include "pipeline/lidar/icp.h"
#include "pipeline/lidar/keyframes_io.h"
#include "pipeline/lidar/scan_prep.h"

namespace rs {

// Covariance of an odometry-fallback constraint (one keyframe step the ICP could not
// register): standard deviations growing linearly with that step's motion. Config key
// lidar_odometry.fallback_odometry_noise (not graph.odometry_random_walk, the random-walk
// model of the pose graph's odometry edges, OdometryRandomWalk in graph_builder.h).
struct FallbackOdometryNoise {
  double sigma_xy_base_m = 0.02;       // Translation std at zero motion (m).
  double sigma_xy_per_m = 0.05;        // Added translation std per metre travelled.
  double sigma_theta_base_rad = 0.01;  // Rotation std at zero motion (rad).
  double sigma_theta_per_rad = 0.05;   // Added rotation std per radian turned.
  double sigma_theta_per_m = 0.02;     // Added rotation std per metre travelled (rad/m).

  void Visit(FieldVisitor& v);
  void Check() const;
};

// Diagonal information of an odometry relative pose i_from_j under the motion model.
Eigen::Matrix3d OdometryInformation(const Se2& i_from_j, const FallbackOdometryNoise& noise);

// Fallback search window: odometry over one keyframe step is good to decimetres.
inline CorrelativeOptions FallbackSearchDefaults() {
  CorrelativeOptions o;
  o.linear_window_m = 0.5;
  o.angular_window_rad = 0.2;
  o.angular_step_rad = 0.01;
  o.resolution_m = 0.05;
  return o;
}

struct LidarOdometryOptions {
  ScanPrepOptions scan_prep;  // Group "scan_prep".
  KeyframeOptions keyframes;  // Group "keyframes".
  IcpOptions icp;             // Group "icp".
  // A consecutive match is poor (odometry fallback) unless AcceptMatch passes: fitness
  // below this (m^2; the paper's 0.1, as rs-lidar-loops; on the simulated chain of
  // tests/lidar/odometry_test.cc correct matches score at most 0.04) ...
  double max_fitness_m2 = 0.1;
  // ... and more than this share of the average prepared point count matched ...
  double min_matched_ratio = 0.5;
  // ... and it departs from the odometry guess by at most this (m) ...
  double max_odometry_deviation_m = 0.5;
  // ... or by more than this rotation (rad).
  double max_odometry_deviation_rad = 0.3;
  // Fallback before raw odometry (as Cartographer / KISS-ICP register against a local map):
  // a pair failing the rules is registered again against a local submap, the last
  // submap_keyframes keyframes placed by the chain, first by ICP from the odometry guess, then
  // from the seeds of a correlative search around it (fallback_search). A success becomes an
  // "icp" constraint with attribute submap (1 = ICP, 2 = correlative seed); 0 disables.
  int submap_keyframes = 5;
  // Local-map registration (KISS-ICP's local map, Cartographer's submap): every keyframe n is
  // first registered by ICP against the last local_map_keyframes keyframes placed by the chain
  // (in the frame of n - 1; fallbacks included, so a match corrects the error a fallback left),
  // and only when that fails against keyframe n - 1 alone, then the submap fallback above.
  // A local-map match is an "icp" constraint with attribute local_map 1; 0 disables.
  int local_map_keyframes = 12;
  CorrelativeOptions fallback_search = FallbackSearchDefaults();  // Group "fallback_search".
  FallbackOdometryNoise fallback_odometry_noise;  // Group "fallback_odometry_noise".
  // Skip edges: keyframe n is also registered against keyframe n - h for every h listed
  // (h >= 2), starting from the composed chain. They bound the heading random walk of the
  // chain (one match over a long baseline replaces h short ones). Accepted by the same
  // rules as chain matches (source "icp-skip"); a failed skip edge is dropped, not replaced.
  std::vector<double> skip_hops = {2, 4, 8, 16};  // Integers.
  // A skip edge is also rejected if it departs from the composed chain by more than this
  // (m): the chain is good to centimetres over these hops, so a larger move is a slide
  // along a featureless corridor, not a correction ...
  double skip_max_deviation_m = 0.1;
  // ... or by more than this rotation (rad).
  double skip_max_deviation_rad = 0.02;
  // A skip edge whose hop spans an odometry fallback is compared with a chain that carries
  // the fallback's error (decimetres, degrees): it may depart by up to this (m) ...
  double skip_fallback_max_deviation_m = 0.5;
  // ... and this rotation (rad), so that it corrects the fallback instead of being rejected
  // and leaving the error in the chain for good. Equal to the two above disables it.
  double skip_fallback_max_deviation_rad = 0.3;

  void Visit(FieldVisitor& v);
  void Check() const;
};

struct LidarOdometryResult {
  std::vector<Keyframe> keyframes;
  std::vector<Constraint> constraints;  // One per consecutive pair, then the skip edges.
  int num_icp = 0;
  int num_fallback = 0;
  int num_session_starts = 0;    // Consecutive keyframe pairs across a session start (no edge).
  int num_local_map = 0;         // Consecutive pairs registered against the local map.
  int num_submap = 0;            // Consecutive pairs rescued by the submap ICP ...
  int num_correlative = 0;       // ... or by a correlative seed against the submap.
  int num_rejected_fitness = 0;  // Consecutive matches failing the paper's fitness < max.
  int num_skip = 0;              // Accepted skip edges.
  int num_skip_rejected = 0;     // Skip edges that failed the acceptance rules.
  int num_scans_unused = 0;      // Outside the odometry time range or too few points.
  double mean_fitness_m2 = 0.0;  // Over accepted ICP matches.
};

// `session_starts_s`: the odometry's session boundaries (segment_starts_s, formats.md). The
// motion across a session start is unknown, so no chain, skip or local-map edge crosses one;
// the sessions are joined later by loop closures.
LidarOdometryResult RunLidarOdometry(const std::vector<ScanPoints>& scans,
                                     const Trajectory& odometry,
                                     const LidarOdometryOptions& options,
                                     const std::vector<double>& session_starts_s = {});

// Statistics as a JSON object text, for the constraints file's top level.
std::string LidarOdometryStatsJson(const LidarOdometryResult& result);

}  // namespace rs
