#include "pipeline/sim/lidar_sim.h"

#include <cmath>
#include <random>

#include "pipeline/core/progress.h"
#include "pipeline/core/trajectory.h"

namespace rs {
namespace sim {

LaserScan CastScan(const WallGrid& grid, const LidarParams& p, const Se2& world_from_sensor,
                   double t_s, std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  LaserScan scan;
  scan.t_s = t_s;
  const double fov_rad = p.fov_deg * kPi / 180.0;
  scan.angle_min_rad = -fov_rad / 2;
  scan.angle_increment_rad = fov_rad / (p.beams - 1);
  scan.range_min_m = p.range_min_m;
  scan.range_max_m = p.range_max_m;
  scan.robot_from_sensor = p.robot_from_sensor;
  scan.ranges_m.resize(p.beams);
  const Eigen::Vector2d origin = world_from_sensor.translation();
  for (int k = 0; k < p.beams; ++k) {
    const double angle =
        world_from_sensor.theta() + scan.angle_min_rad + k * scan.angle_increment_rad;
    const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
    const double noise = p.range_noise_m * normal(*rng);
    const bool dropout = uniform(*rng) < p.dropout_probability;
    double r = grid.CastRay(origin, dir, p.range_max_m);
    if (std::isfinite(r)) r += noise;
    if (dropout || !std::isfinite(r) || r < p.range_min_m || r > p.range_max_m) r = 0.0;
    scan.ranges_m[k] = static_cast<float>(std::round(r * 1000.0) / 1000.0);
  }
  return scan;
}

std::vector<LaserScan> SimulateLidar(const WallGrid& grid, const LidarParams& p,
                                     const Trajectory& gt, uint64_t seed) {
  std::vector<LaserScan> scans;
  if (gt.empty()) return scans;
  std::mt19937_64 rng(seed);
  const double t0 = gt.front().t_s, t1 = gt.back().t_s;
  const size_t n = static_cast<size_t>(std::floor((t1 - t0) * p.rate_hz + 1e-9)) + 1;
  Progress progress("simulate lidar", n);
  for (size_t k = 0; k < n; ++k) {
    progress.Update(k);
    const double t = std::round((t0 + k / p.rate_hz) * 1000.0) / 1000.0;
    const Se2 world_from_sensor = *InterpolateAt(gt, t) * p.robot_from_sensor;
    scans.push_back(CastScan(grid, p, world_from_sensor, t, &rng));
  }
  progress.Done();
  return scans;
}

}  // namespace sim
}  // namespace rs
