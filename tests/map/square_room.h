// A 6 m x 6 m square room and exact scans of it from a loop of 12 poses (seeded), shared by
// the occupancy tests and the map-quality tests.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "pipeline/core/se2.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/lidar/keyframes_io.h"
#include "pipeline/map/occupancy.h"
#include "tests/lidar/synthetic_scans.h"

namespace rs::test {

inline std::vector<Segment> SquareRoom() {
  auto s = [](double x0, double y0, double x1, double y1) {
    return Segment{Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1)};
  };
  return {s(0, 0, 6, 0), s(6, 0, 6, 6), s(6, 6, 0, 6), s(0, 6, 0, 0)};
}

// Scans of the square room from a loop of exact poses.
inline std::vector<PosedScan> RoomScans() {
  std::mt19937 rng(9);
  std::vector<PosedScan> out;
  for (int k = 0; k < 12; ++k) {
    const double a = 2 * kPi * k / 12;
    const Se2 world_from_robot(3 + 1.5 * std::cos(a), 3 + 1.5 * std::sin(a), a + kPi / 2);
    const ScanPoints s = CastScan(SquareRoom(), world_from_robot, Se2(), 0.01, &rng);
    out.push_back({world_from_robot, ToDouble(s)});
  }
  return out;
}

// Eight scans of the square room along a short curve (seeded), their keyframes, the true
// poses and a drifted copy of them: the input of a rasterize run with a comparison map.
struct RoomRun {
  std::vector<ScanPoints> scans;
  std::vector<Keyframe> keyframes;
  Trajectory truth, shifted;
  RoomRun() {
    std::mt19937 rng(4);
    for (int k = 0; k < 8; ++k) {
      const Se2 pose(1.5 + 0.4 * k, 2.0 + 0.2 * k, 0.3 * k);
      scans.push_back(CastScan(SquareRoom(), pose, Se2(0.1, 0.0, 0.0), 0.01, &rng, 541, 10.0 + k));
      keyframes.push_back({10.0 + k, k, 0});
      truth.push_back({10.0 + k, pose});
      shifted.push_back({10.0 + k, Se2(0.0, 0.3 * k, 0.05 * k) * truth.back().world_from_robot});
    }
  }
};

}  // namespace rs::test
