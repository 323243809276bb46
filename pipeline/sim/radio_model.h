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
  // A proven upper bound of At(p), at most pi^14/14! (1.0047e-4) per cosine above it (0.01 dB
  // at 256 cosines of 4 dB; typically 1e-3 dB): each cosine is bounded by the Taylor sum T12 after
  // reduction to [-pi, pi], plus a slack for the rounding of the reduction and of both sums. No
  // libm calls and no branches, so the loop vectorizes: several times cheaper than At. What the
  // radio model uses to skip readings that cannot reach the threshold.
  double UpperBound(const Eigen::Vector2d& p_in_world) const;

 private:
  double amplitude_;
  std::vector<Eigen::Vector2d> frequency_;  // rad/m
  std::vector<double> phase_;
  // The frequencies again, as two arrays (the vectorized loop of UpperBound), and
  // sum_k |wx_k|, sum_k |wy_k|, sum_k |phase_k| (its rounding slack).
  std::vector<double> wx_, wy_;
  double abs_wx_sum_ = 0.0, abs_wy_sum_ = 0.0, abs_phase_sum_ = 0.0;
  double max_abs_w_ = 0.0;  // max_k |wx_k| + |wy_k| (rad/m): phases stay below 1e15 rad.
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

// True when the reading of tx at p is provably below params.threshold_dbm whatever the noise
// and bias beyond offset_db (the device bias plus this scan's noise), so that it is always
// missed: the mean without walls plus ShadowingField::UpperBound, less the walls crossed, summed
// only as far as needed (WallGrid::LossReaches). False when it cannot be proven (the exact
// reading may still be below the threshold).
bool ProvablyBelowThreshold(const Transmitter& tx, const RadioParams& params, const WallGrid& grid,
                            const Eigen::Vector2d& p_in_world, double offset_db);

// Probability that a reading `margin_db` above the threshold is missed.
double MissProbability(const RadioParams& params, double margin_db);

// Scans of every device of one technology along the ground truth. For LTE each device only
// hears transmitters whose id starts with "lte:<its earfcn>:". The scans are computed on
// `threads` threads from random numbers drawn ahead in one stream: identical on any number.
// Readings ProvablyBelowThreshold are skipped unevaluated (they are always missed); with
// `skip_provably_missed` false every reading is evaluated in full, the reference of the tests
// (the same scans, bit for bit).
std::vector<RadioScan> SimulateRadio(Technology tech, const RadioParams& params,
                                     const std::vector<Transmitter>& transmitters,
                                     const WallGrid& grid, const Trajectory& ground_truth,
                                     uint64_t seed, int threads = 1,
                                     bool skip_provably_missed = true);

// Transmitters of a world, with their seeded shadowing fields.
std::vector<Transmitter> WifiTransmitters(const World& world, uint64_t seed);
std::vector<Transmitter> LteTransmitters(const World& world, uint64_t seed);

// Seeds derived from a master seed and a stream name (SplitMix64-style mixing).
uint64_t DeriveSeed(uint64_t seed, const std::string& stream, uint64_t index = 0);

}  // namespace sim
}  // namespace rs
