// A synthetic path-loss world for radio tests: a walker loops a rectangular corridor several
// times while phones scan WiFi access points with log-distance path loss and Gaussian noise.
#pragma once

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "pipeline/core/types.h"

namespace rs::radio {

struct SyntheticWorld {
  Trajectory ground_truth;  // Also used as (perfect) odometry.
  std::vector<RadioScan> scans;
};

// Loops of a 40 m x 20 m rectangle at 1 m/s, one scan per second per device, `num_aps` access
// points uniformly in [-10, 50] x [-10, 30], RSS = -35 - 45 log10(d) + N(0, noise_db), readings
// below -90 dBm are not reported.
inline SyntheticWorld MakeSyntheticWorld(int num_loops, int num_aps, double noise_db,
                                         unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-10.0, 50.0), uy(-10.0, 30.0);
  std::normal_distribution<double> noise(0.0, noise_db);
  std::vector<Eigen::Vector2d> aps;
  for (int k = 0; k < num_aps; ++k) aps.emplace_back(ux(rng), uy(rng));
  SyntheticWorld w;
  const double perimeter = 120.0;
  const int steps = static_cast<int>(num_loops * perimeter);  // 1 m per second.
  for (int n = 0; n <= steps; ++n) {
    double s = std::fmod(static_cast<double>(n), perimeter);
    Eigen::Vector2d p;
    double heading;
    if (s < 40) {
      p = {s, 0}, heading = 0;
    } else if (s < 60) {
      p = {40, s - 40}, heading = M_PI / 2;
    } else if (s < 100) {
      p = {40 - (s - 60), 20}, heading = M_PI;
    } else {
      p = {0, 20 - (s - 100)}, heading = -M_PI / 2;
    }
    const double t = static_cast<double>(n);
    w.ground_truth.push_back({t, Se2(p.x(), p.y(), heading)});
    for (int dev = 0; dev < 2; ++dev) {
      RadioScan scan;
      scan.t_s = t + 0.3 * dev;
      scan.device = dev == 0 ? "phone-a" : "phone-b";
      for (int k = 0; k < num_aps; ++k) {
        const double d = std::max(1.0, (aps[k] - p).norm());
        const double rss = -35.0 - 45.0 * std::log10(d) + noise(rng);
        if (rss < -90.0) continue;
        char id[32];
        std::snprintf(id, sizeof(id), "ap:%02d", k);
        scan.readings.push_back({id, rss});
      }
      w.scans.push_back(scan);
    }
  }
  return w;
}

}  // namespace rs::radio
