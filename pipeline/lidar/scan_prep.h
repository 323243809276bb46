// Scan preparation (range limits, invalid-beam removal, mounting pose, downsampling) and
// keyframe selection by travelled distance, rotation and time.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"

namespace rs {

struct ScanPrepOptions {
  // Returns closer than this are dropped, on top of the scan's own range_min (m).
  double range_min_m = 0.1;
  // Returns farther than this are dropped, on top of the scan's own range_max (m).
  double range_max_m = 20.0;
  // Beam index ranges to drop, as inclusive pairs [first0, last0, first1, last1, ...]
  // (e.g. beams that see the robot's own body).
  std::vector<double> excluded_beams;
  // A point whose neighbouring beams' points are both farther than this is dropped as a
  // mixed/spurious return (m); 0 disables.
  double isolated_point_m = 0.3;
  // Sensor mounting [x_m, y_m, theta_rad] on the robot; empty = the scan's metadata.
  std::vector<double> robot_from_sensor;
  // Voxel grid cell for downsampling: one centroid per occupied cell (m); 0 disables.
  double voxel_m = 0.1;
  // After the voxel grid, keep at most this many points by uniform stride; 0 = no cap.
  int max_points = 0;
  // Scans with fewer points than this after preparation are not used (keyframes skip them).
  int min_points = 30;

  void Visit(FieldVisitor& v);
  void Check() const;
};

// A prepared scan: points in the ROBOT frame, in beam order.
struct PreparedScan {
  double t_s = 0.0;
  Se2 robot_from_sensor;
  std::vector<Eigen::Vector2d> p_in_robot;
};

PreparedScan PrepareScan(const ScanPoints& scan, const ScanPrepOptions& options);

// Deterministic voxel-grid downsampling: the centroid of each occupied cell, cells in the
// order of their first point.
std::vector<Eigen::Vector2d> VoxelDownsample(const std::vector<Eigen::Vector2d>& points,
                                             double voxel_m);

struct KeyframeOptions {
  // A new keyframe once the robot travelled this far since the last one (m).
  double min_translation_m = 0.5;
  // ... or turned this much (rad).
  double min_rotation_rad = 0.25;
  // ... or this much time passed (s); 0 disables the time criterion.
  double max_interval_s = 0.0;

  void Visit(FieldVisitor& v);
  void Check() const;
};

// Selects keyframes among scans with times `times_s` and odometry poses `odom_from_robot`
// (at each scan time). `usable[k]` false skips scan k. The first usable scan is always a
// keyframe. Returns scan indices, increasing.
std::vector<int> SelectKeyframes(const std::vector<double>& times_s,
                                 const std::vector<Se2>& odom_from_robot,
                                 const std::vector<bool>& usable, const KeyframeOptions& options);

}  // namespace rs
