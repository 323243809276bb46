// The campaign simulator: world description -> rs::Campaign with ground truth.
#pragma once

#include <cstdint>

#include "pipeline/core/options.h"
#include "pipeline/io/campaign.h"
#include "pipeline/sim/world.h"

namespace rs {

// Options of rs-simulate (config section "simulate").
struct SimulateOptions {
  int seed = 1;       // Master seed of every random stream (noise, shadowing, drift).
  bool lidar = true;  // Simulate LiDAR scans (false: lidar.txt has no scans).
  bool wifi = true;   // Simulate WiFi scans.
  bool lte = true;    // Simulate LTE scans.

  void Visit(FieldVisitor& v) {
    v.Field("seed", &seed, "master random seed (>= 0)");
    v.Field("lidar", &lidar, "simulate the 2D LiDAR");
    v.Field("wifi", &wifi, "simulate WiFi scans");
    v.Field("lte", &lte, "simulate LTE scans");
  }
  void Check() const { Require(seed >= 0, "seed", "must be >= 0"); }
};

// Simulates the whole campaign. Each component draws from its own random stream derived from
// the seed, so switching LiDAR off leaves the radio and odometry data unchanged.
Campaign Simulate(const World& world, const SimulateOptions& options);

}  // namespace rs
