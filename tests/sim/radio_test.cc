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

TEST(RadioTest, ShadowingAtLeastIsAtOrProvablyBelowTheFloor) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-300, 300), floor_db(-10.0, 40.0);
  int exact = 0, early = 0;
  for (int f = 0; f < 40; ++f) {
    const ShadowingField field(4.0 + f % 3, 5.0, sim::DeriveSeed(13, "atleast", f));
    for (int k = 0; k < 250; ++k) {
      const Eigen::Vector2d p(u(rng), u(rng));
      const double floor = floor_db(rng), value = field.At(p);
      const double got = field.AtLeast(p, floor);
      if (std::isinf(got)) {
        ASSERT_LT(got, 0.0);
        ASSERT_LT(value, floor);  // Only when the full sum is below the floor ...
        ++early;
      } else {
        ASSERT_EQ(got, value);  // ... otherwise bit for bit the same sum.
        ++exact;
      }
    }
  }
  EXPECT_GT(early, 3000);  // Floors of 20-40 dB are far above 4-6 dB shadowing.
  EXPECT_GT(exact, 1500);
  // A floor below what the field reaches always gives the exact value.
  const ShadowingField field(4.0, 5.0, 21);
  EXPECT_EQ(field.AtLeast({3, 4}, -1e9), field.At({3, 4}));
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
