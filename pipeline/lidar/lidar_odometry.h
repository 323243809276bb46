// ICP odometry chain between keyframes (the Radio+LiDAR SLAM front end): consecutive
// keyframes are registered with odometry as the initial guess; each result becomes an SE2
// constraint (source "icp") with information from the fit, or, when the match is poor, the
// odometry relative pose (source "odometry-fallback") with motion-model information.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"
#include "pipeline/lidar/icp.h"
#include "pipeline/lidar/keyframes_io.h"
#include "pipeline/lidar/scan_prep.h"

namespace rs {

// Odometry motion model: standard deviations growing with the relative motion.
struct OdometryNoiseOptions {
  double sigma_xy_base_m = 0.02;       // Translation std at zero motion (m).
  double sigma_xy_per_m = 0.05;        // Added translation std per metre travelled.
  double sigma_theta_base_rad = 0.01;  // Rotation std at zero motion (rad).
  double sigma_theta_per_rad = 0.05;   // Added rotation std per radian turned.
  double sigma_theta_per_m = 0.02;     // Added rotation std per metre travelled (rad/m).

  void Visit(FieldVisitor& v);
  void Check() const;
};

// Diagonal information of an odometry relative pose i_from_j under the motion model.
Eigen::Matrix3d OdometryInformation(const Se2& i_from_j, const OdometryNoiseOptions& noise);

struct LidarOdometryOptions {
  ScanPrepOptions scan_prep;  // Group "scan_prep".
  KeyframeOptions keyframes;  // Group "keyframes".
  IcpOptions icp;             // Group "icp".
  // A consecutive match is poor (odometry fallback) if its fitness exceeds this (m^2) ...
  double max_fitness_m2 = 0.02;
  // ... or fewer than this share of the average prepared point count matched ...
  double min_matched_ratio = 0.5;
  // ... or it departs from the odometry guess by more than this (m) ...
  double max_odometry_deviation_m = 0.5;
  // ... or by more than this rotation (rad).
  double max_odometry_deviation_rad = 0.3;
  OdometryNoiseOptions odometry_noise;  // Group "odometry_noise".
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

  void Visit(FieldVisitor& v);
  void Check() const;
};

struct LidarOdometryResult {
  std::vector<Keyframe> keyframes;
  std::vector<Constraint> constraints;  // One per consecutive pair, then the skip edges.
  int num_icp = 0;
  int num_fallback = 0;
  int num_skip = 0;              // Accepted skip edges.
  int num_skip_rejected = 0;     // Skip edges that failed the acceptance rules.
  int num_scans_unused = 0;      // Outside the odometry time range or too few points.
  double mean_fitness_m2 = 0.0;  // Over accepted ICP matches.
};

LidarOdometryResult RunLidarOdometry(const std::vector<ScanPoints>& scans,
                                     const Trajectory& odometry,
                                     const LidarOdometryOptions& options);

// Statistics as a JSON object text, for the constraints file's top level.
std::string LidarOdometryStatsJson(const LidarOdometryResult& result);

}  // namespace rs
