#include "pipeline/sim/radio_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pipeline/core/parallel.h"
#include "pipeline/core/progress.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/io/campaign.h"

namespace rs {
namespace sim {
namespace {

uint64_t Mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double Round(double v, double step) { return std::round(v / step) * step; }

}  // namespace

// UpperBound is compiled for AVX-512, AVX2 and the x86-64 baseline, chosen at load time by the
// CPU (GCC function multi-versioning); only the speed differs (every version is a proven bound,
// and the scans never depend on its exact value).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define RS_SIM_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define RS_SIM_VECTOR_CLONES
#endif

uint64_t DeriveSeed(uint64_t seed, const std::string& stream, uint64_t index) {
  uint64_t h = Mix(seed);
  for (char c : stream) h = Mix(h ^ static_cast<unsigned char>(c));
  return Mix(h ^ Mix(index));
}

ShadowingField::ShadowingField(double sigma_db, double decorrelation_m, uint64_t seed, int features)
    : amplitude_(sigma_db * std::sqrt(2.0 / features)) {
  // Spectral density of exp(-|h| / d_c) in 2D is a bivariate Cauchy with scale 1 / d_c:
  // w = z / (|g| d_c), z ~ N(0, I2), g ~ N(0, 1).
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 2.0 * kPi);
  for (int k = 0; k < features; ++k) {
    const double zx = normal(rng), zy = normal(rng);
    const double g = std::max(std::abs(normal(rng)), 1e-6);
    frequency_.emplace_back(zx / (g * decorrelation_m), zy / (g * decorrelation_m));
    phase_.push_back(uniform(rng));
    wx_.push_back(frequency_.back().x());
    wy_.push_back(frequency_.back().y());
    abs_wx_sum_ += std::abs(wx_.back());
    abs_wy_sum_ += std::abs(wy_.back());
    abs_phase_sum_ += std::abs(phase_.back());
    max_abs_w_ = std::max(max_abs_w_, std::abs(wx_.back()) + std::abs(wy_.back()));
  }
}

double ShadowingField::At(const Eigen::Vector2d& p) const {
  double sum = 0.0;
  for (size_t k = 0; k < phase_.size(); ++k) sum += std::cos(frequency_[k].dot(p) + phase_[k]);
  return amplitude_ * sum;
}

RS_SIM_VECTOR_CLONES double ShadowingField::UpperBound(const Eigen::Vector2d& p) const {
  constexpr double kTwoPi = 2.0 * kPi, kInvTwoPi = 1.0 / (2.0 * kPi);
  // Adding and subtracting 1.5 * 2^52 rounds to the nearest integer (|v| < 2^51), branch-free.
  constexpr double kRound = 6755399441055744.0;
  const double px = p.x(), py = p.y();
  const size_t n = phase_.size();
  // Every phase below 1e15 rad (then |turns| < 2^51); else only cos <= 1 is used (also for a
  // negative amplitude, which no world has: sigma_db >= 0).
  if (max_abs_w_ * std::max(std::abs(px), std::abs(py)) + kTwoPi >= 1e15 || amplitude_ < 0.0) {
    return std::abs(amplitude_) * static_cast<double>(n);
  }
  const double* wx = wx_.data();
  const double* wy = wy_.data();
  const double* ph = phase_.data();
  // Blocks of bounds first (a loop without a reduction or a branch, which the compiler
  // vectorizes), then summed pairwise (halving loops, which vectorize too).
  constexpr size_t kBlock = 64;
  double bounds[kBlock];
  double sum = 0.0;
  for (size_t k0 = 0; k0 < n; k0 += kBlock) {
    const size_t m = std::min(kBlock, n - k0);
    std::fill(bounds + m, bounds + kBlock, 0.0);
    for (size_t j = 0; j < m; ++j) {
      const size_t k = k0 + j;
      const double theta = wx[k] * px + wy[k] * py + ph[k];
      const double turns = (theta * kInvTwoPi + kRound) - kRound;
      const double a = std::abs(theta - turns * kTwoPi);  // In [0, pi] up to rounding.
      // cos a <= T12(a), the Taylor sum up to a^12 / 12! (every real a; the partial sums ending
      // in a positive term bound cos from above); within pi^14/14! (1.0047e-4) of cos a on [0, pi].
      // Evaluated as (c0 + c1 a2) + a4 (c2 + c3 a2) + a8 (c4 + c5 a2 + c6 a4) (Estrin: a short
      // dependency chain), with the reciprocal factorials as constants.
      const double a2 = a * a, a4 = a2 * a2, a8 = a4 * a4;
      constexpr double c2 = 1.0 / 24, c3 = -1.0 / 720, c4 = 1.0 / 40320, c5 = -1.0 / 3628800,
                       c6 = 1.0 / 479001600;
      bounds[j] = (1.0 - 0.5 * a2) + a4 * (c2 + c3 * a2) + a8 * ((c4 + c5 * a2) + c6 * a4);
    }
    for (size_t half = kBlock / 2; half >= 1; half /= 2) {
      for (size_t j = 0; j < half; ++j) bounds[j] += bounds[j + half];
    }
    sum += bounds[0];
  }
  // Rounding: theta differs from At's by a few ulp of |wx px| + |wy py| + |phase| and its
  // reduction by a few ulp of |theta|, which moves the cosine by as much (|d cos| <= |d a|);
  // the polynomial and both sums of n terms in [-1, 1.0002] round by less than n^2 ulp(1).
  const double slack =
      1e-14 * (abs_wx_sum_ * std::abs(px) + abs_wy_sum_ * std::abs(py) + abs_phase_sum_) +
      1e-12 * static_cast<double>(n) * static_cast<double>(n) + 1e-12;
  return amplitude_ * (sum + slack) + 1e-12 * std::abs(amplitude_ * sum);
}

double MeanRssDbm(const Transmitter& tx, const RadioParams& params, const WallGrid& grid,
                  const Eigen::Vector2d& p) {
  const double d_m = std::max(1.0, (p - tx.position_m).norm());
  const double walls_db =
      grid.CappedLoss(tx.position_m, p, params.wall_attenuation_scale, params.max_wall_loss_db);
  return tx.p0_dbm - 10.0 * tx.path_loss_exponent * std::log10(d_m) - walls_db -
         params.penetration_loss_db;
}

bool ProvablyBelowThreshold(const Transmitter& tx, const RadioParams& params, const WallGrid& grid,
                            const Eigen::Vector2d& p, double offset_db) {
  // Covers the rounding of the reading's own sum (mean + shadowing + offset, ~1e-13 dB).
  constexpr double kSlackDb = 1e-6;
  const double d_m = std::max(1.0, (p - tx.position_m).norm());
  const double open_dbm =
      tx.p0_dbm - 10.0 * tx.path_loss_exponent * std::log10(d_m) - params.penetration_loss_db;
  // The wall loss that would put the reading below the threshold; the walls add at most
  // max_wall_loss_db.
  const double need_db =
      open_dbm + tx.shadowing.UpperBound(p) + offset_db - params.threshold_dbm + kSlackDb;
  if (!(need_db <= params.max_wall_loss_db)) return false;
  return grid.LossReaches(tx.position_m, p, params.wall_attenuation_scale, need_db);
}

double MissProbability(const RadioParams& params, double margin_db) {
  if (margin_db < 0.0) return 1.0;
  if (params.miss_ramp_db <= 0.0) return params.miss_probability;
  const double ramp = std::clamp(1.0 - margin_db / params.miss_ramp_db, 0.0, 1.0);
  return params.miss_probability + (1.0 - params.miss_probability) * ramp * ramp;
}

namespace {

// The transmitters a device hears: every one for WiFi, its band's cells for LTE.
std::vector<const Transmitter*> HeardBy(Technology tech, const RadioDevice& dev,
                                        const std::vector<Transmitter>& transmitters) {
  std::vector<const Transmitter*> heard;
  const std::string prefix = "lte:" + std::to_string(dev.earfcn) + ":";
  for (const Transmitter& tx : transmitters) {
    if (tech == Technology::kWifi || tx.id.compare(0, prefix.size(), prefix) == 0) {
      heard.push_back(&tx);
    }
  }
  return heard;
}

// One scan at p from its random draws: draws[2 i] is the noise (dB) and draws[2 i + 1] the
// miss draw of heard[i]. Readings sorted by transmitter id.
RadioScan ScanAt(Technology tech, const RadioParams& params, const RadioDevice& dev,
                 const std::vector<const Transmitter*>& heard, const WallGrid& grid, double t_s,
                 const Eigen::Vector2d& p, const double* draws, bool skip_provably_missed) {
  RadioScan scan;
  scan.t_s = t_s;
  scan.technology = tech;
  scan.device = dev.name;
  for (size_t i = 0; i < heard.size(); ++i) {
    const Transmitter* tx = heard[i];
    const double noise = draws[2 * i], u = draws[2 * i + 1];
    // A reading below the threshold is missed whenever u < 1 (MissProbability is 1 there), so
    // one that provably is needs neither its exact walls nor its exact shadowing.
    if (skip_provably_missed && u < 1.0 &&
        ProvablyBelowThreshold(*tx, params, grid, p, dev.bias_db + noise)) {
      continue;
    }
    const double mean_dbm = MeanRssDbm(*tx, params, grid, p);
    const double rss = mean_dbm + tx->shadowing.At(p) + dev.bias_db + noise;
    if (u < MissProbability(params, rss - params.threshold_dbm)) continue;
    scan.readings.push_back({tx->id, std::clamp(Round(rss, 0.1), -160.0, 0.0)});
  }
  std::sort(
      scan.readings.begin(), scan.readings.end(),
      [](const RssReading& a, const RssReading& b) { return a.transmitter_id < b.transmitter_id; });
  return scan;
}

}  // namespace

std::vector<RadioScan> SimulateRadio(Technology tech, const RadioParams& params,
                                     const std::vector<Transmitter>& transmitters,
                                     const WallGrid& grid, const Trajectory& gt, uint64_t seed,
                                     int threads, bool skip_provably_missed) {
  std::vector<RadioScan> scans;
  if (gt.empty()) return scans;
  const double t_end = gt.back().t_s;
  constexpr size_t kChunk = 512;  // Scans whose random numbers are drawn ahead at once.
  for (size_t d = 0; d < params.devices.size(); ++d) {
    const RadioDevice& dev = params.devices[d];
    std::mt19937_64 rng(DeriveSeed(seed, TechnologyName(tech), d));
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const std::vector<const Transmitter*> heard = HeardBy(tech, dev, transmitters);
    const size_t n_scans =
        static_cast<size_t>(std::max(0.0, (t_end - dev.offset_s) / dev.period_s)) + 1;
    Progress progress(std::string("simulate ") + TechnologyName(tech) + " " + dev.name, n_scans);
    std::vector<double> times, draws;
    for (size_t k0 = 0; k0 < n_scans; k0 += kChunk) {
      progress.Update(k0);
      // The random numbers in the order of a scan-by-scan simulation: the time jitter, then a
      // noise and a miss draw for every transmitter (so streams stay aligned), ...
      times.clear();
      draws.clear();
      for (size_t k = k0; k < std::min(n_scans, k0 + kChunk); ++k) {
        const double jitter = dev.jitter_s * (2.0 * uniform(rng) - 1.0);
        const double t = Round(dev.offset_s + k * dev.period_s + jitter, 0.001);
        if (t < gt.front().t_s || t > t_end) continue;
        times.push_back(t);
        for (size_t i = 0; i < heard.size(); ++i) {
          draws.push_back(params.noise_sigma_db * normal(rng));
          draws.push_back(uniform(rng));
        }
      }
      // ... then the scans, each from its own draws: the same on any number of threads.
      std::vector<RadioScan> chunk(times.size());
      ParallelFor(times.size(), threads, [&](size_t j) {
        chunk[j] = ScanAt(tech, params, dev, heard, grid, times[j],
                          InterpolateAt(gt, times[j])->translation(),
                          draws.data() + 2 * heard.size() * j, skip_provably_missed);
      });
      for (RadioScan& scan : chunk) {
        if (!scan.readings.empty()) scans.push_back(std::move(scan));
      }
    }
    progress.Done();
  }
  std::stable_sort(scans.begin(), scans.end(),
                   [](const RadioScan& a, const RadioScan& b) { return a.t_s < b.t_s; });
  return scans;
}

std::vector<Transmitter> WifiTransmitters(const World& world, uint64_t seed) {
  std::vector<Transmitter> out;
  for (const AccessPoint& ap : world.aps) {
    out.push_back({WifiBssid(ap.id), ap.position_m, ap.p0_dbm, ap.path_loss_exponent,
                   ShadowingField(ap.shadowing_sigma_db, world.wifi.shadowing_decorrelation_m,
                                  DeriveSeed(seed, "wifi-shadowing", ap.id))});
  }
  return out;
}

std::vector<Transmitter> LteTransmitters(const World& world, uint64_t seed) {
  std::vector<Transmitter> out;
  for (const LteCell& c : world.cells) {
    out.push_back({LteCellId(c.earfcn, c.pci), c.position_m, c.p0_dbm, c.path_loss_exponent,
                   ShadowingField(c.shadowing_sigma_db, world.lte.shadowing_decorrelation_m,
                                  DeriveSeed(seed, "lte-shadowing",
                                             static_cast<uint64_t>(c.earfcn) * 1000 + c.pci))});
  }
  return out;
}

}  // namespace sim
}  // namespace rs
