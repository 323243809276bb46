#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "pipeline/sim/radio_model.h"
#include "pipeline/sim/world.h"

namespace rs {
namespace {

using sim::ShadowingField;
using sim::Transmitter;

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= a.size();
  mb /= b.size();
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

// Pairs of points at a given separation, over many independent fields.
double PairCorrelation(double separation_m, double* variance) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-100, 100), ua(-kPi, kPi);
  std::vector<double> a, b;
  for (int f = 0; f < 200; ++f) {
    const ShadowingField field(4.0, 5.0, sim::DeriveSeed(11, "test", f));
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector2d p(u(rng), u(rng));
      const double t = ua(rng);
      a.push_back(field.At(p));
      b.push_back(field.At(p + separation_m * Eigen::Vector2d(std::cos(t), std::sin(t))));
    }
  }
  double s2 = 0;
  for (double v : a) s2 += v * v;
  *variance = s2 / a.size();
  return Correlation(a, b);
}

TEST(RadioTest, ShadowingUpperBoundIsAboveTheFieldAndTight) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-2000, 2000);
  double max_gap_db = 0.0;
  for (int f = 0; f < 60; ++f) {
    // 4-8 dB, decorrelation 0.5-20 m (the heavy Cauchy tail gives some very high frequencies),
    // 256 or an odd number of features (a partial block).
    const double sigma_db = 4.0 + f % 5, d_c = 0.5 + 19.5 * (f % 7) / 6.0;
    const int features = f % 4 == 3 ? 77 : 256;
    const ShadowingField field(sigma_db, d_c, sim::DeriveSeed(13, "bound", f), features);
    const double amplitude = sigma_db * std::sqrt(2.0 / features);
    for (int k = 0; k < 400; ++k) {
      const Eigen::Vector2d p(u(rng), u(rng) / (k % 2 ? 1.0 : 30.0));
      const double value = field.At(p), bound = field.UpperBound(p);
      ASSERT_GE(bound, value) << f << " " << k;
      // T12 is within 1.0047e-4 of cos on [0, pi]; the rest is rounding slack (~1e-7 dB).
      ASSERT_LE(bound - value, amplitude * features * 1.005e-4 + 1e-6) << f << " " << k;
      max_gap_db = std::max(max_gap_db, bound - value);
    }
  }
  EXPECT_GT(max_gap_db, 0.0);
  EXPECT_LT(max_gap_db, 0.02);
  // Phases of 1e15 rad and beyond are not reduced: the bound is then cos <= 1 for every term.
  const ShadowingField field(4.0, 5.0, 21);
  EXPECT_EQ(field.UpperBound({1e16, 0.0}), 4.0 * std::sqrt(2.0 / 256) * 256);
  EXPECT_GE(field.UpperBound({1e16, 0.0}), field.At({1e16, 0.0}));
}

TEST(RadioTest, ShadowingIsSpatiallyCorrelated) {
  double var_db2;
  const double near = PairCorrelation(0.5, &var_db2);
  EXPECT_NEAR(var_db2, 16.0, 2.5);  // sigma = 4 dB.
  const double mid = PairCorrelation(5.0, &var_db2);
  const double far = PairCorrelation(30.0, &var_db2);
  // Gudmundson: exp(-0.5 / 5) = 0.90, exp(-1) = 0.37, exp(-6) = 0.002.
  EXPECT_GT(near, 0.8);
  EXPECT_NEAR(mid, 0.37, 0.12);
  EXPECT_LT(std::abs(far), 0.1);
}

// A world of walls for the propagation tests; no walls unless given.
RadioParams Params() {
  RadioParams p;
  p.shadowing_sigma_db = 4.0;
  p.noise_sigma_db = 2.0;
  p.threshold_dbm = -150.0;
  p.miss_probability = 0.0;
  p.miss_ramp_db = 0.0;
  p.devices.push_back({"p", 1.0, 0.2, 0.0, 0.0, 0});
  return p;
}

Transmitter Tx(int id, const Eigen::Vector2d& at, double n) {
  return {WifiBssid(id), at, -40.0, n, ShadowingField(4.0, 5.0, sim::DeriveSeed(5, "tx", id))};
}

// A trajectory that stands still at point k during [k - 0.45, k + 0.45] s; the test device
// scans once per second with +-0.2 s jitter, so scan k is taken at point k.
Trajectory Visit(const std::vector<Eigen::Vector2d>& points) {
  Trajectory t;
  for (size_t k = 0; k < points.size(); ++k) {
    t.push_back({k - 0.45, Se2(points[k], 0.0)});
    t.push_back({k + 0.45, Se2(points[k], 0.0)});
  }
  return t;
}

Trajectory Stand(const Eigen::Vector2d& p, double duration_s) {
  return {{0.0, Se2(p, 0.0)}, {duration_s, Se2(p, 0.0)}};
}

TEST(RadioTest, MeanRssFallsWithDistanceAsLogDistanceModel) {
  // 30 transmitters at the origin, readings at random distances 2..60 m: least-squares fit of
  // RSS = a + b * 10 log10(d) recovers b = -n.
  std::vector<Transmitter> txs;
  for (int k = 0; k < 30; ++k) txs.push_back(Tx(k, {0, 0}, 2.5));
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ud(2, 60), ua(-kPi, kPi);
  std::vector<Eigen::Vector2d> points;
  for (int k = 0; k < 300; ++k) {
    const double d = ud(rng), a = ua(rng);
    points.push_back(d * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  const sim::WallGrid grid({}, 1.0);
  const auto scans = sim::SimulateRadio(Technology::kWifi, Params(), txs, grid, Visit(points), 9);
  ASSERT_EQ(scans.size(), 300u);
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  std::map<int, std::pair<double, int>> bins;  // 10 m bins of distance.
  for (size_t k = 0; k < scans.size(); ++k) {
    const double x = 10 * std::log10(points[k].norm());
    ASSERT_EQ(scans[k].readings.size(), 30u);
    for (const RssReading& r : scans[k].readings) {
      sx += x, sy += r.rss_dbm, sxx += x * x, sxy += x * r.rss_dbm, ++n;
      auto& b = bins[static_cast<int>(points[k].norm() / 10)];
      b.first += r.rss_dbm;
      ++b.second;
    }
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double intercept = (sy - slope * sx) / n;
  EXPECT_NEAR(slope, -2.5, 0.15);
  EXPECT_NEAR(intercept, -40.0, 2.5);
  double previous = 0.0;
  for (const auto& [bin, sum] : bins) {
    const double mean = sum.first / sum.second;
    if (bin > 0) {
      EXPECT_LT(mean, previous) << "bin " << bin;
    }
    previous = mean;
  }
}

TEST(RadioTest, WallsAttenuateByTheirLoss) {
  // A wall at x = 5 blocks the half-plane x > 5; points at 10 m from the APs on both sides.
  const std::vector<Wall> walls = {{{{5, -100}, {5, 100}}, 8.0}};
  const sim::WallGrid grid(walls, 1.0);
  const RadioParams params = Params();
  std::vector<Transmitter> txs;
  for (int k = 0; k < 100; ++k) txs.push_back(Tx(100 + k, {0, 0}, 2.0));
  EXPECT_NEAR(sim::MeanRssDbm(txs[0], params, grid, {-10, 0}) -
                  sim::MeanRssDbm(txs[0], params, grid, {10, 0}),
              8.0, 1e-9);
  std::vector<Eigen::Vector2d> front, behind;
  for (int k = 0; k < 60; ++k) {
    const double a = -kPi / 4 + (kPi / 2) * k / 59.0;  // |angle| <= 45 deg: x >= 7.07.
    behind.emplace_back(10 * std::cos(a), 10 * std::sin(a));
    front.emplace_back(-10 * std::cos(a), 10 * std::sin(a));
  }
  auto mean_rss = [&](const std::vector<Eigen::Vector2d>& pts) {
    const auto scans = sim::SimulateRadio(Technology::kWifi, params, txs, grid, Visit(pts), 4);
    double sum = 0;
    int count = 0;
    for (const RadioScan& s : scans) {
      for (const RssReading& r : s.readings) sum += r.rss_dbm, ++count;
    }
    return sum / count;
  };
  EXPECT_NEAR(mean_rss(front) - mean_rss(behind), 8.0, 1.5);
}

TEST(RadioTest, PerScanNoiseThresholdAndMisses) {
  RadioParams params = Params();
  const sim::WallGrid grid({}, 1.0);
  std::vector<Transmitter> txs = {Tx(1, {0, 0}, 2.0)};
  // Standing still at 10 m for 2000 scans: the spread is the per-scan noise only.
  const auto scans =
      sim::SimulateRadio(Technology::kWifi, params, txs, grid, Stand({10, 0}, 2000.0), 2);
  double sum = 0, sum2 = 0;
  for (const RadioScan& s : scans)
    sum += s.readings[0].rss_dbm, sum2 += std::pow(s.readings[0].rss_dbm, 2);
  const double mean = sum / scans.size();
  EXPECT_GT(scans.size(), 1990u);
  EXPECT_NEAR(std::sqrt(sum2 / scans.size() - mean * mean), 2.0, 0.15);
  // Threshold just below the mean: about half are below it and many near it are missed.
  params.threshold_dbm = mean - 1.0;
  params.miss_probability = 0.05;
  params.miss_ramp_db = 6.0;
  const auto weak =
      sim::SimulateRadio(Technology::kWifi, params, txs, grid, Stand({10, 0}, 2000.0), 2);
  for (const RadioScan& s : weak) EXPECT_GE(s.readings[0].rss_dbm, params.threshold_dbm - 0.05);
  EXPECT_LT(weak.size(), 0.4 * scans.size());
  EXPECT_GT(weak.size(), 0.05 * scans.size());
  EXPECT_NEAR(sim::MissProbability(params, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(sim::MissProbability(params, 3.0), 0.05 + 0.95 * 0.25, 1e-12);
  EXPECT_NEAR(sim::MissProbability(params, 20.0), 0.05, 1e-12);
  EXPECT_NEAR(sim::MissProbability(params, -1.0), 1.0, 1e-12);
}

// 300 transmitters over a 600 m x 60 m site of rooms (walls every 12 m in x, 10 m in y, doors
// in none: every path crosses walls), heard at the building world's threshold.
struct Site {
  std::vector<Wall> walls;
  std::vector<Transmitter> txs;
  RadioParams params;
  Site() {
    for (int x = 0; x <= 600; x += 12) walls.push_back({{{x + 0.0, 0.0}, {x + 0.0, 60.0}}, 5.0});
    for (int y = 0; y <= 60; y += 10) walls.push_back({{{0.0, y + 0.0}, {600.0, y + 0.0}}, 3.0});
    std::mt19937_64 rng(6);
    std::uniform_real_distribution<double> ux(0, 600), uy(0, 60);
    for (int k = 0; k < 300; ++k) txs.push_back(Tx(k, {ux(rng), uy(rng)}, 2.5));
    params = Params();
    params.threshold_dbm = -95.0;
    params.max_wall_loss_db = 30.0;
    params.miss_probability = 0.03;
    params.miss_ramp_db = 6.0;
    params.devices.push_back({"q", 2.0, 0.3, 0.5, 3.0, 0});
  }
};

TEST(RadioTest, ProvablyBelowThresholdOnlyForReadingsBelowIt) {
  const Site site;
  const sim::WallGrid grid(site.walls, 1.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0, 600), uy(0, 60), offset(-8.0, 8.0);
  int proven = 0, below = 0, above = 0;
  for (int i = 0; i < 20000; ++i) {
    const Transmitter& tx = site.txs[i % site.txs.size()];
    const Eigen::Vector2d p(ux(rng), uy(rng));
    const double offset_db = offset(rng);
    const double rss = sim::MeanRssDbm(tx, site.params, grid, p) + tx.shadowing.At(p) + offset_db;
    const bool is_below = rss < site.params.threshold_dbm;
    if (sim::ProvablyBelowThreshold(tx, site.params, grid, p, offset_db)) {
      ASSERT_TRUE(is_below) << i;
      ++proven;
    }
    (is_below ? below : above) += 1;
  }
  EXPECT_GT(above, 1000);
  // Nearly every reading below the threshold is proven so (the bound is within 0.01 dB).
  EXPECT_GT(proven, below * 99 / 100);
}

TEST(RadioTest, SkippingProvablyMissedReadingsGivesTheSameScans) {
  const Site site;
  const sim::WallGrid grid(site.walls, 1.0);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> ux(0, 600), uy(0, 60);
  std::vector<Eigen::Vector2d> points;
  for (int k = 0; k < 150; ++k) points.emplace_back(ux(rng), uy(rng));
  const Trajectory gt = Visit(points);
  for (int threads : {1, 2}) {
    const auto fast =
        sim::SimulateRadio(Technology::kWifi, site.params, site.txs, grid, gt, 3, threads);
    const auto full =
        sim::SimulateRadio(Technology::kWifi, site.params, site.txs, grid, gt, 3, threads, false);
    ASSERT_EQ(fast.size(), full.size());
    size_t readings = 0;
    for (size_t k = 0; k < full.size(); ++k) {
      ASSERT_EQ(fast[k].t_s, full[k].t_s);
      ASSERT_EQ(fast[k].device, full[k].device);
      ASSERT_EQ(fast[k].readings.size(), full[k].readings.size()) << k;
      for (size_t i = 0; i < full[k].readings.size(); ++i) {
        ASSERT_EQ(fast[k].readings[i].transmitter_id, full[k].readings[i].transmitter_id);
        ASSERT_EQ(fast[k].readings[i].rss_dbm, full[k].readings[i].rss_dbm);
      }
      readings += full[k].readings.size();
    }
    // Heard: some of the 300 per scan (the rest are far behind walls and skipped).
    EXPECT_GT(readings, 5 * full.size());
    EXPECT_LT(readings, 100 * full.size());
  }
}

TEST(RadioTest, LteDeviceHearsOnlyItsBand) {
  RadioParams params = Params();
  params.devices[0].earfcn = 1300;
  const sim::WallGrid grid({}, 1.0);
  std::vector<Transmitter> txs;
  for (int band : {1300, 3050}) {
    txs.push_back({"lte:" + std::to_string(band) + ":7",
                   {300, 0},
                   -10.0,
                   3.0,
                   ShadowingField(6.0, 10.0, band)});
  }
  const auto scans = sim::SimulateRadio(Technology::kLte, params, txs, grid, Stand({0, 0}, 50), 1);
  ASSERT_GT(scans.size(), 40u);
  for (const RadioScan& s : scans) {
    ASSERT_EQ(s.readings.size(), 1u);
    EXPECT_EQ(s.readings[0].transmitter_id, "lte:1300:7");
    EXPECT_EQ(s.technology, Technology::kLte);
  }
}

}  // namespace
}  // namespace rs
