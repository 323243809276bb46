#include "pipeline/lidar/scan_prep.h"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace rs {

void ScanPrepOptions::Visit(FieldVisitor& v) {
  v.Field("range_min_m", &range_min_m, "drop returns closer than this (m)");
  v.Field("range_max_m", &range_max_m, "drop returns farther than this (m)");
  v.Field("excluded_beams", &excluded_beams,
          "inclusive beam index ranges to drop: [first0, last0, first1, last1, ...]");
  v.Field("isolated_point_m", &isolated_point_m,
          "drop a point whose neighbouring beams' points are both farther (m); 0 = off");
  v.Field("robot_from_sensor", &robot_from_sensor,
          "sensor mounting [x_m, y_m, theta_rad]; empty = from the scan metadata");
  v.Field("voxel_m", &voxel_m, "voxel grid cell for downsampling (m); 0 = off");
  v.Field("max_points", &max_points, "cap on points per scan after the voxel grid; 0 = none");
  v.Field("min_points", &min_points, "scans with fewer prepared points are not used");
}

void ScanPrepOptions::Check() const {
  Require(range_min_m >= 0.0, "range_min_m", "must be >= 0");
  Require(range_max_m > range_min_m, "range_max_m", "must be > range_min_m");
  Require(excluded_beams.size() % 2 == 0, "excluded_beams", "must hold pairs [first, last]");
  for (size_t i = 0; i + 1 < excluded_beams.size(); i += 2) {
    Require(excluded_beams[i] >= 0 && excluded_beams[i] <= excluded_beams[i + 1], "excluded_beams",
            "each pair needs 0 <= first <= last");
  }
  Require(isolated_point_m >= 0.0, "isolated_point_m", "must be >= 0");
  Require(robot_from_sensor.empty() || robot_from_sensor.size() == 3, "robot_from_sensor",
          "must be empty or [x_m, y_m, theta_rad]");
  Require(voxel_m >= 0.0, "voxel_m", "must be >= 0");
  Require(max_points >= 0, "max_points", "must be >= 0");
  Require(min_points >= 3, "min_points", "must be >= 3");
}

std::vector<Eigen::Vector2d> VoxelDownsample(const std::vector<Eigen::Vector2d>& points,
                                             double voxel_m) {
  if (voxel_m <= 0.0) return points;
  std::unordered_map<int64_t, int> cell_to_slot;
  cell_to_slot.reserve(points.size() * 2);
  std::vector<Eigen::Vector2d> sums;
  std::vector<int> counts;
  for (const Eigen::Vector2d& p : points) {
    const int64_t ix = static_cast<int64_t>(std::floor(p.x() / voxel_m));
    const int64_t iy = static_cast<int64_t>(std::floor(p.y() / voxel_m));
    const int64_t key = (ix << 32) ^ (iy & 0xffffffffLL);
    auto [it, inserted] = cell_to_slot.emplace(key, static_cast<int>(sums.size()));
    if (inserted) {
      sums.push_back(p);
      counts.push_back(1);
    } else {
      sums[it->second] += p;
      ++counts[it->second];
    }
  }
  for (size_t i = 0; i < sums.size(); ++i) sums[i] /= counts[i];
  return sums;
}

PreparedScan PrepareScan(const ScanPoints& scan, const ScanPrepOptions& options) {
  PreparedScan out;
  out.t_s = scan.t_s;
  out.robot_from_sensor = options.robot_from_sensor.size() == 3
                              ? Se2(options.robot_from_sensor[0], options.robot_from_sensor[1],
                                    options.robot_from_sensor[2])
                              : scan.robot_from_sensor;
  const double r_min = std::max(options.range_min_m, scan.range_min_m);
  const double r_max =
      std::min(options.range_max_m, scan.range_max_m > 0 ? scan.range_max_m : options.range_max_m);
  // Range limits, excluded beams, non-finite points.
  std::vector<Eigen::Vector2d> kept;
  kept.reserve(scan.p_in_sensor.size());
  for (size_t k = 0; k < scan.p_in_sensor.size(); ++k) {
    const Eigen::Vector2d p = scan.p_in_sensor[k].cast<double>();
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
    const double r = p.norm();
    if (r < r_min || r > r_max) continue;
    const int beam = k < scan.beam.size() ? scan.beam[k] : static_cast<int>(k);
    bool excluded = false;
    for (size_t e = 0; e + 1 < options.excluded_beams.size(); e += 2) {
      if (beam >= options.excluded_beams[e] && beam <= options.excluded_beams[e + 1]) {
        excluded = true;
      }
    }
    if (!excluded) kept.push_back(p);
  }
  // Isolated returns: both beam neighbours far away.
  std::vector<Eigen::Vector2d> clean;
  clean.reserve(kept.size());
  const double iso_sq = options.isolated_point_m * options.isolated_point_m;
  for (size_t k = 0; k < kept.size(); ++k) {
    if (options.isolated_point_m > 0.0) {
      const bool near_prev = k > 0 && (kept[k] - kept[k - 1]).squaredNorm() <= iso_sq;
      const bool near_next = k + 1 < kept.size() && (kept[k] - kept[k + 1]).squaredNorm() <= iso_sq;
      if (!near_prev && !near_next) continue;
    }
    clean.push_back(out.robot_from_sensor * kept[k]);
  }
  std::vector<Eigen::Vector2d> down = VoxelDownsample(clean, options.voxel_m);
  if (options.max_points > 0 && static_cast<int>(down.size()) > options.max_points) {
    std::vector<Eigen::Vector2d> capped;
    capped.reserve(options.max_points);
    const double stride = static_cast<double>(down.size()) / options.max_points;
    for (int i = 0; i < options.max_points; ++i) {
      capped.push_back(down[static_cast<size_t>(i * stride)]);
    }
    down = std::move(capped);
  }
  out.p_in_robot = std::move(down);
  return out;
}

void KeyframeOptions::Visit(FieldVisitor& v) {
  v.Field("min_translation_m", &min_translation_m,
          "new keyframe after this travelled distance since the last one (m)");
  v.Field("min_rotation_rad", &min_rotation_rad, "... or after this rotation (rad)");
  v.Field("max_interval_s", &max_interval_s, "... or after this time (s); 0 = off");
}

void KeyframeOptions::Check() const {
  Require(min_translation_m > 0.0, "min_translation_m", "must be > 0");
  Require(min_rotation_rad > 0.0, "min_rotation_rad", "must be > 0");
  Require(max_interval_s >= 0.0, "max_interval_s", "must be >= 0");
}

std::vector<int> SelectKeyframes(const std::vector<double>& times_s,
                                 const std::vector<Se2>& odom_from_robot,
                                 const std::vector<bool>& usable, const KeyframeOptions& options) {
  std::vector<int> keyframes;
  double travelled_m = 0.0;
  int last = -1, prev_usable = -1;
  for (int k = 0; k < static_cast<int>(odom_from_robot.size()); ++k) {
    if (k < static_cast<int>(usable.size()) && !usable[k]) continue;
    if (prev_usable >= 0) {
      travelled_m +=
          (odom_from_robot[k].translation() - odom_from_robot[prev_usable].translation()).norm();
    }
    prev_usable = k;
    bool take = last < 0;
    if (!take) {
      const double turned_rad =
          std::abs(NormalizeAngle(odom_from_robot[k].theta() - odom_from_robot[last].theta()));
      take = travelled_m >= options.min_translation_m || turned_rad >= options.min_rotation_rad;
      if (!take && options.max_interval_s > 0.0 && k < static_cast<int>(times_s.size())) {
        take = times_s[k] - times_s[last] >= options.max_interval_s;
      }
    }
    if (take) {
      keyframes.push_back(k);
      last = k;
      travelled_m = 0.0;
    }
  }
  return keyframes;
}

}  // namespace rs
