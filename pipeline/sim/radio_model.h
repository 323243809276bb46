// Radio propagation: log-distance path loss with multi-wall attenuation, spatially correlated
// log-normal shadowing, per-scan noise, a detection threshold and random misses.
//   RSS = P0 - 10 n log10(d / 1 m) - min(cap, scale * sum of crossed wall losses)
//         - penetration + S(x) + bias_device + N(0, noise^2)
// S is a zero-mean Gaussian random field with Gudmundson correlation
// sigma^2 exp(-|x - x'| / d_c), realized with random Fourier features.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "pipeline/core/types.h"
#include "pipeline/sim/geometry.h"
#include "pipeline/sim/world.h"

namespace rs {
namespace sim {

class ShadowingField {
 public:
  ShadowingField(double sigma_db, double decorrelation_m, uint64_t seed, int features = 256);
  double At(const Eigen::Vector2d& p_in_world) const;
  // At(p), bit for bit, when it is >= floor_db; -infinity as soon as the cosines summed so far
  // prove it is below floor_db (every one still to come adds at most the amplitude).
  double AtLeast(const Eigen::Vector2d& p_in_world, double floor_db) const;

 private:
  double amplitude_;
  std::vector<Eigen::Vector2d> frequency_;  // rad/m
  std::vector<double> phase_;
};

// One transmitter as the propagation model sees it.
struct Transmitter {
  std::string id;
  Eigen::Vector2d position_m;
  double p0_dbm;
  double path_loss_exponent;
  ShadowingField shadowing;
};

// Mean RSS (no shadowing, no noise) at p from a transmitter.
double MeanRssDbm(const Transmitter& tx, const RadioParams& params, const WallGrid& grid,
                  const Eigen::Vector2d& p_in_world);

// Probability that a reading `margin_db` above the threshold is missed.
double MissProbability(const RadioParams& params, double margin_db);

// Scans of every device of one technology along the ground truth. For LTE each device only
// hears transmitters whose id starts with "lte:<its earfcn>:". The scans are computed on
// `threads` threads from random numbers drawn ahead in one stream: identical on any number.
std::vector<RadioScan> SimulateRadio(Technology tech, const RadioParams& params,
                                     const std::vector<Transmitter>& transmitters,
                                     const WallGrid& grid, const Trajectory& ground_truth,
                                     uint64_t seed, int threads = 1);

// Transmitters of a world, with their seeded shadowing fields.
std::vector<Transmitter> WifiTransmitters(const World& world, uint64_t seed);
std::vector<Transmitter> LteTransmitters(const World& world, uint64_t seed);

// Seeds derived from a master seed and a stream name (SplitMix64-style mixing).
uint64_t DeriveSeed(uint64_t seed, const std::string& stream, uint64_t index = 0);

}  // namespace sim
}  // namespace rs
