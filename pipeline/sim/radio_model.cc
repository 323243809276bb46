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
  }
}

double ShadowingField::At(const Eigen::Vector2d& p) const {
  double sum = 0.0;
  for (size_t k = 0; k < phase_.size(); ++k) sum += std::cos(frequency_[k].dot(p) + phase_[k]);
  return amplitude_ * sum;
}

double ShadowingField::AtLeast(const Eigen::Vector2d& p, double floor_db) const {
  // Each cosine still to come adds at most 1 to the sum. The slack covers the rounding of the
  // partial sums (~1e-13 dB), so the early answer is never wrong.
  constexpr double kSlackDb = 1e-6;
  constexpr size_t kCheckEvery = 16;
  const size_t n = phase_.size();
  double sum = 0.0;
  for (size_t k = 0; k < n; ++k) {
    sum += std::cos(frequency_[k].dot(p) + phase_[k]);  // As in At: the same sum, bit for bit.
    if (k % kCheckEvery == kCheckEvery - 1 &&
        amplitude_ * (sum + static_cast<double>(n - 1 - k)) + kSlackDb < floor_db) {
      return -std::numeric_limits<double>::infinity();
    }
  }
  return amplitude_ * sum;
}

double MeanRssDbm(const Transmitter& tx, const RadioParams& params, const WallGrid& grid,
                  const Eigen::Vector2d& p) {
  const double d_m = std::max(1.0, (p - tx.position_m).norm());
  const double walls_db =
      grid.CappedLoss(tx.position_m, p, params.wall_attenuation_scale, params.max_wall_loss_db);
  return tx.p0_dbm - 10.0 * tx.path_loss_exponent * std::log10(d_m) - walls_db -
         params.penetration_loss_db;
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
                 const Eigen::Vector2d& p, const double* draws) {
  RadioScan scan;
  scan.t_s = t_s;
  scan.technology = tech;
  scan.device = dev.name;
  for (size_t i = 0; i < heard.size(); ++i) {
    const Transmitter* tx = heard[i];
    const double noise = draws[2 * i], u = draws[2 * i + 1];
    // A reading below the threshold is always missed (MissProbability 1 > u), so the
    // shadowing is summed only as far as it could still lift the reading to the threshold.
    const double mean_dbm = MeanRssDbm(*tx, params, grid, p);
    double shadowing_db =
        tx->shadowing.AtLeast(p, params.threshold_dbm - mean_dbm - dev.bias_db - noise);
    if (u >= 1.0) shadowing_db = tx->shadowing.At(p);  // Never missed: the exact value.
    const double rss = mean_dbm + shadowing_db + dev.bias_db + noise;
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
                                     int threads) {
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
        chunk[j] =
            ScanAt(tech, params, dev, heard, grid, times[j],
                   InterpolateAt(gt, times[j])->translation(), draws.data() + 2 * heard.size() * j);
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
