// Test helper: ray-cast 2D laser scans of a few wall segments (fixed-seed noise).
#pragma once

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "pipeline/core/types.h"

namespace rs::test {

// A 10 m x 7 m room with a pillar and an inner wall stub, corner at the origin.
inline std::vector<Segment> Room() {
  auto s = [](double x0, double y0, double x1, double y1) {
    return Segment{Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1)};
  };
  return {s(0, 0, 10, 0),   s(10, 0, 10, 7),  s(10, 7, 0, 7),      s(0, 7, 0, 0),
          s(6, 0, 6, 2.5),  s(3, 4, 4, 4),    s(4, 4, 4, 5),       s(4, 5, 3, 5),
          s(3, 5, 3, 4),    s(7.5, 5, 9, 6.2), s(1.5, 1.0, 2.5, 1.6)};
}

// Distance along the ray from o in direction d to the nearest segment (inf if none).
inline double CastRay(const std::vector<Segment>& walls, const Eigen::Vector2d& o,
                      const Eigen::Vector2d& d) {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& w : walls) {
    const Eigen::Vector2d e = w.b - w.a;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const Eigen::Vector2d ao = w.a - o;
    const double t = (ao.x() * e.y() - ao.y() * e.x()) / den;
    const double u = (ao.x() * d.y() - ao.y() * d.x()) / den;
    if (t > 0 && u >= 0 && u <= 1 && t < best) best = t;
  }
  return best;
}

// A UST-20LX-like scan (270 deg, `beams` beams, 20 m) from world_from_robot.
inline ScanPoints CastScan(const std::vector<Segment>& walls, const Se2& world_from_robot,
                           const Se2& robot_from_sensor, double noise_m, std::mt19937* rng,
                           int beams = 1081, double t_s = 0.0) {
  ScanPoints s;
  s.t_s = t_s;
  s.angle_min_rad = -0.75 * kPi;
  s.angle_increment_rad = 1.5 * kPi / (beams - 1);
  s.range_min_m = 0.02;
  s.range_max_m = 20.0;
  s.num_beams = beams;
  s.robot_from_sensor = robot_from_sensor;
  const Se2 world_from_sensor = world_from_robot * robot_from_sensor;
  std::normal_distribution<double> noise(0.0, noise_m);
  for (int k = 0; k < beams; ++k) {
    const double a = world_from_sensor.theta() + s.angle_min_rad + k * s.angle_increment_rad;
    const double r =
        CastRay(walls, world_from_sensor.translation(), Eigen::Vector2d(std::cos(a), std::sin(a)));
    if (!(r < s.range_max_m)) continue;
    const double rn = r + (noise_m > 0 ? noise(*rng) : 0.0);
    const double b = s.angle_min_rad + k * s.angle_increment_rad;
    s.p_in_sensor.emplace_back(static_cast<float>(rn * std::cos(b)),
                               static_cast<float>(rn * std::sin(b)));
    s.beam.push_back(static_cast<uint16_t>(k));
  }
  return s;
}

// Points of a scan in the sensor frame as doubles.
inline std::vector<Eigen::Vector2d> ToDouble(const ScanPoints& s) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : s.p_in_sensor) out.push_back(p.cast<double>());
  return out;
}

}  // namespace rs::test
