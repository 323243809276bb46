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
  return {s(0, 0, 10, 0),  s(10, 0, 10, 7),   s(10, 7, 0, 7),       s(0, 7, 0, 0),
          s(6, 0, 6, 2.5), s(3, 4, 4, 4),     s(4, 4, 4, 5),        s(4, 5, 3, 5),
          s(3, 5, 3, 4),   s(7.5, 5, 9, 6.2), s(1.5, 1.0, 2.5, 1.6)};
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

namespace rs::test {

// A ring corridor (outer 16 m x 12 m, 2 m wide) with niches and pillars at irregular
// spacing so that corridor sections are not self-similar.
inline std::vector<Segment> RingCorridor() {
  auto s = [](double x0, double y0, double x1, double y1) {
    return Segment{Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1)};
  };
  std::vector<Segment> w = {s(0, 0, 16, 0), s(16, 0, 16, 12), s(16, 12, 0, 12), s(0, 12, 0, 0),
                            s(2, 2, 14, 2), s(14, 2, 14, 10), s(14, 10, 2, 10), s(2, 10, 2, 2)};
  // Boxes on the inner wall and pillars in the corridor.
  const double boxes[][4] = {{3.5, 2, 4.2, 2.4},   {7.0, 2, 8.5, 2.3},   {11.0, 2, 11.4, 2.6},
                             {14, 3.0, 14.5, 3.8}, {14, 6.5, 14.3, 8.0}, {12.0, 9.6, 12.8, 10},
                             {8.0, 9.5, 8.4, 10},  {4.0, 9.7, 5.5, 10},  {1.6, 8.0, 2, 8.9},
                             {1.5, 4.0, 2, 4.4},   {9.5, 0, 10.3, 0.5},  {15.4, 5, 16, 5.7},
                             {5.8, 11.6, 6.9, 12}, {0, 6.2, 0.3, 7.5}};
  for (const auto& b : boxes) {
    w.push_back(s(b[0], b[1], b[2], b[1]));
    w.push_back(s(b[2], b[1], b[2], b[3]));
    w.push_back(s(b[2], b[3], b[0], b[3]));
    w.push_back(s(b[0], b[3], b[0], b[1]));
  }
  return w;
}

// Ground truth poses around the ring's centreline (1, 1) -> (15, 1) -> (15, 11) -> (1, 11),
// counter-clockwise, `laps` laps, `step_m` apart, turning smoothly at the corners.
inline Trajectory RingPath(double laps, double step_m, double dt_s) {
  const Eigen::Vector2d corners[4] = {{1, 1}, {15, 1}, {15, 11}, {1, 11}};
  const double perimeter = 48.0;
  Trajectory out;
  const int n = static_cast<int>(laps * perimeter / step_m);
  for (int k = 0; k <= n; ++k) {
    double s = std::fmod(k * step_m, perimeter);
    int side = 0;
    double lengths[4] = {14, 10, 14, 10};
    while (s > lengths[side]) {
      s -= lengths[side];
      side = (side + 1) % 4;
    }
    const Eigen::Vector2d a = corners[side], b = corners[(side + 1) % 4];
    const Eigen::Vector2d p = a + (b - a) * (s / lengths[side]);
    // Heading blends into the next side over the last 0.5 m.
    const double heading = side * kPi / 2;
    const double blend = std::max(0.0, (s - (lengths[side] - 0.5)) / 0.5);
    out.push_back({k * dt_s, Se2(p, heading + blend * kPi / 2)});
  }
  return out;
}

}  // namespace rs::test
