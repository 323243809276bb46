// The simulated ring-corridor run shared by the LiDAR odometry and loop tests: truth, drifting
// odometry, biased radio poses and 1081-beam scans with 1 cm noise (fixed seed).
#pragma once

#include <random>
#include <vector>

#include "pipeline/core/trajectory.h"
#include "pipeline/core/types.h"
#include "tests/lidar/synthetic_scans.h"

namespace rs {
namespace test {

struct SimRun {
  Trajectory truth, odometry, radio;
  std::vector<ScanPoints> scans;
  SimRun() {
    std::mt19937 rng(2024);
    truth = RingPath(1.4, 0.2, 0.5);  // 0.4 m/s, 2 Hz scans.
    const Se2 mount(0.2, 0.0, 0.0);
    const auto walls = RingCorridor();
    // Odometry: 2% scale error and 0.01 rad/m heading drift; radio: 1.5 m / 0.05 rad bias
    // plus 0.5 m noise.
    std::normal_distribution<double> radio_noise(0.0, 0.5);
    Se2 odom = truth.front().world_from_robot;
    for (size_t k = 0; k < truth.size(); ++k) {
      if (k > 0) {
        const Se2 d = Between(truth[k - 1].world_from_robot, truth[k].world_from_robot);
        const double dist = d.translation().norm();
        odom = odom * Se2(1.02 * d.x(), 1.02 * d.y(), d.theta() + 0.01 * dist);
      }
      odometry.push_back({truth[k].t_s, odom});
      if (k % 5 == 0) {
        radio.push_back({truth[k].t_s, Se2(1.5 + radio_noise(rng), -1.0 + radio_noise(rng), 0.05) *
                                           truth[k].world_from_robot});
      }
      scans.push_back(
          CastScan(walls, truth[k].world_from_robot, mount, 0.01, &rng, 1081, truth[k].t_s));
    }
  }
};

inline const SimRun& TheRun() {
  static const SimRun run;
  return run;
}

inline Se2 TruthBetween(const SimRun& r, double t_i, double t_j) {
  return Between(*InterpolateAt(r.truth, t_i), *InterpolateAt(r.truth, t_j));
}

}  // namespace test
}  // namespace rs
