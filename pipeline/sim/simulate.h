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
  // Split the campaign into this many sessions of equal duration (SplitIntoSessions): each
  // session after the first has its odometry start at a random pose, as separately recorded
  // runs would. 1 = one continuous campaign.
  int sessions = 1;
  // Half-width of the square the random session start positions are drawn from (m).
  double session_start_spread_m = 50.0;
  // Threads that compute the radio scans (random numbers are drawn ahead in one stream, so
  // the campaign is identical on any number).
  int threads = 1;

  void Visit(FieldVisitor& v) {
    v.Field("seed", &seed, "master random seed (>= 0)");
    v.Field("lidar", &lidar, "simulate the 2D LiDAR");
    v.Field("wifi", &wifi, "simulate WiFi scans");
    v.Field("lte", &lte, "simulate LTE scans");
    v.Field("sessions", &sessions, "split into this many sessions with unknown start poses");
    v.Field("session_start_spread_m", &session_start_spread_m,
            "session start positions uniform in +-this (m), headings uniform");
    v.Field("threads", &threads, "threads of the radio simulation (same output on any number)");
  }
  void Check() const {
    Require(seed >= 0, "seed", "must be >= 0");
    Require(sessions >= 1 && sessions <= 1000, "sessions", "must be in [1, 1000]");
    Require(session_start_spread_m >= 0.0, "session_start_spread_m", "must be >= 0");
    Require(threads >= 1 && threads <= 64, "threads", "must be in [1, 64]");
  }
};

// Simulates the whole campaign. Each component draws from its own random stream derived from
// the seed, so switching LiDAR off leaves the radio and odometry data unchanged.
Campaign Simulate(const World& world, const SimulateOptions& options);

// Splits the campaign's odometry into `sessions` sessions of equal duration named
// "session<k>". Session k > 0 is re-based so that its odometry starts at a pose drawn from
// `seed` (position uniform in +-spread_m, heading uniform): its frame is unknown and no motion
// links it to the session before. The odometry within each session is unchanged, so is the
// ground truth, radio and LiDAR.
void SplitIntoSessions(int sessions, double spread_m, uint64_t seed, Campaign* campaign);

}  // namespace rs
