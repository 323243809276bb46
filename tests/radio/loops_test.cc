#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <stdexcept>
#include <tuple>

#include "pipeline/core/trajectory.h"
#include "pipeline/radio/loops.h"
#include "pipeline/radio/similarity.h"
#include "synthetic_world.h"

namespace rs::radio {
namespace {

// Random fingerprints at t = n s along a straight odometry line at 1 m/s (travelled = t).
struct RandomCase {
  FingerprintSet set;
  Trajectory odometry;
};

RandomCase MakeRandomCase(int num_fingerprints, int num_transmitters, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> count(1, 8), pick(0, num_transmitters - 1);
  std::uniform_real_distribution<double> dbm(-95.0, -35.0);
  std::vector<RadioScan> scans;
  RandomCase c;
  for (int n = 0; n < num_fingerprints; ++n) {
    RadioScan s;
    s.t_s = n;
    s.device = "p";
    std::map<int, double> chosen;
    const int k = count(rng);
    for (int m = 0; m < k; ++m) chosen[pick(rng)] = dbm(rng);
    for (const auto& [id, v] : chosen) s.readings.push_back({"tx" + std::to_string(id), v});
    scans.push_back(s);
    c.odometry.push_back({static_cast<double>(n), Se2(n, 0.0, 0.0)});
  }
  FingerprintOptions o;
  o.transform = "offset";  // The paper's transform, as the expected values assume.
  o.merge_window_s = 0.0;
  c.set = BuildFingerprints(scans, Technology::kWifi, o);
  return c;
}

RadioModel SimpleModel() {
  RadioModel m;
  // mu falls 12 -> 2 m, var 9 -> 1; the 0.5 / 0.9 quantiles fall 10 -> 1 and 20 -> 4 m.
  m.quantile_levels = {0.5, 0.9};
  m.lookup = {{0.0, 10, 12.0, 9.0, {10.0, 20.0}}, {1.0, 10, 2.0, 1.0, {1.0, 4.0}}};
  return m;
}

// max_model_sigma_m drops exactly the closures whose model spread sd(d|s) exceeds it (after
// thinning) and counts them; 0 keeps all.
TEST(DetectRadioLoops, BroadModelSpreadRejected) {
  const RandomCase c = MakeRandomCase(400, 30, 5);
  RadioLoopOptions o;
  o.min_travel_m = 25.5;
  o.min_similarity = 0.6;  // SimpleModel: sd(d|s) from 2.05 m at s = 0.6 to 1 m at s = 1.
  o.max_model_sigma_m = 0.0;
  RadioLoopStats all_stats, gated_stats;
  const auto all = DetectRadioLoops(c.set, c.odometry, SimpleModel(), o, &all_stats);
  o.max_model_sigma_m = 1.5;
  const auto gated = DetectRadioLoops(c.set, c.odometry, SimpleModel(), o, &gated_stats);
  std::vector<Constraint> expected;
  for (const Constraint& k : all) {
    if (k.sigma_m <= 1.5) expected.push_back(k);
  }
  ASSERT_GT(expected.size(), 10u);
  ASSERT_GT(all.size(), expected.size() + 10);
  ASSERT_EQ(gated.size(), expected.size());
  for (size_t k = 0; k < gated.size(); ++k) {
    EXPECT_EQ(gated[k].t_i_s, expected[k].t_i_s);
    EXPECT_EQ(gated[k].t_j_s, expected[k].t_j_s);
    EXPECT_LE(gated[k].sigma_m, 1.5);
  }
  EXPECT_EQ(all_stats.too_broad, 0);
  EXPECT_EQ(gated_stats.too_broad, static_cast<long long>(all.size() - gated.size()));
  EXPECT_EQ(gated_stats.accepted, static_cast<long long>(gated.size()));
  o.max_model_sigma_m = -1.0;
  EXPECT_THROW(o.Check(), std::invalid_argument);
}

TEST(InvertedIndex, CandidatesEqualBruteForce) {
  const RandomCase c = MakeRandomCase(400, 30, 3);
  ASSERT_EQ(c.set.fingerprints.size(), 400u);
  RadioLoopOptions o;
  o.thin_cluster_m = 0.0;  // No thinning: every pair above the threshold.
  o.max_per_node = 0;
  o.min_travel_m = 25.5;
  o.min_similarity = 0.6;
  o.place_similarity = 0.0;  // The inverted index (place_index_test.cc tests the place search).
  RadioLoopStats stats;
  const auto loops = DetectRadioLoops(c.set, c.odometry, SimpleModel(), o, &stats);
  std::vector<std::tuple<double, double, double>> expected;
  long long sharing = 0;
  const auto& f = c.set.fingerprints;
  for (size_t i = 0; i < f.size(); ++i) {
    for (size_t j = i + 1; j < f.size(); ++j) {
      if (!(f[j].t_s - f[i].t_s > o.min_travel_m)) continue;
      int common = 0;
      const double s = Similarity(f[i], f[j], &common);
      sharing += common > 0;
      if (s > o.min_similarity) expected.emplace_back(f[i].t_s, f[j].t_s, s);
    }
  }
  ASSERT_GT(expected.size(), 100u);
  ASSERT_EQ(loops.size(), expected.size());
  for (size_t k = 0; k < loops.size(); ++k) {
    EXPECT_EQ(loops[k].t_i_s, std::get<0>(expected[k]));
    EXPECT_EQ(loops[k].t_j_s, std::get<1>(expected[k]));
    EXPECT_EQ(loops[k].attributes[0].second, std::get<2>(expected[k]));
  }
  EXPECT_EQ(stats.num_fingerprints, 400);
  EXPECT_EQ(stats.candidates_examined, sharing);
  EXPECT_EQ(stats.above_similarity, static_cast<long long>(expected.size()));
  EXPECT_EQ(stats.accepted, static_cast<long long>(loops.size()));
}

TEST(RadioLoops, MinTravelAppliesOnlyWithinASession) {
  const RandomCase c = MakeRandomCase(400, 30, 5);
  RadioLoopOptions o;
  o.thin_cluster_m = 0.0;
  o.max_per_node = 0;
  o.min_travel_m = 25.5;
  o.min_similarity = 0.6;
  const std::vector<double> starts = {100.0, 250.5};  // Sessions [0, 100), [100, 250], [251, ..
  const auto session = [&](double t) {
    return static_cast<int>(std::upper_bound(starts.begin(), starts.end(), t) - starts.begin());
  };
  const auto loops = DetectRadioLoops(c.set, c.odometry, SimpleModel(), o, nullptr, starts);
  std::vector<std::pair<double, double>> expected;
  int near_cross = 0;
  const auto& f = c.set.fingerprints;
  for (size_t i = 0; i < f.size(); ++i) {
    for (size_t j = i + 1; j < f.size(); ++j) {
      const bool cross = session(f[i].t_s) != session(f[j].t_s);
      if (!cross && !(f[j].t_s - f[i].t_s > o.min_travel_m)) continue;
      if (Similarity(f[i], f[j], nullptr) <= o.min_similarity) continue;
      expected.emplace_back(f[i].t_s, f[j].t_s);
      near_cross += cross && f[j].t_s - f[i].t_s <= o.min_travel_m;
    }
  }
  EXPECT_GT(near_cross, 0);  // Pairs the single-session rule would have dropped.
  ASSERT_EQ(loops.size(), expected.size());
  for (size_t k = 0; k < loops.size(); ++k) {
    EXPECT_EQ(loops[k].t_i_s, expected[k].first);
    EXPECT_EQ(loops[k].t_j_s, expected[k].second);
  }
  // Scope "campaign": the rule of one odometry, sessions or not.
  o.min_travel_scope = "campaign";
  EXPECT_EQ(DetectRadioLoops(c.set, c.odometry, SimpleModel(), o, nullptr, starts).size(),
            DetectRadioLoops(c.set, c.odometry, SimpleModel(), o, nullptr).size());
  EXPECT_LT(DetectRadioLoops(c.set, c.odometry, SimpleModel(), o, nullptr, starts).size(),
            loops.size());
}

TEST(RadioLoops, ConstraintsCarryModelValues) {
  const RandomCase c = MakeRandomCase(200, 20, 11);
  RadioLoopOptions o;
  o.min_similarity = 0.7;  // The paper's threshold, no thinning.
  o.thin_cluster_m = 0.0;
  o.max_per_node = 0;
  o.min_travel_m = 10.0;
  const RadioModel model = SimpleModel();
  const auto loops = DetectRadioLoops(c.set, c.odometry, model, o, nullptr);
  ASSERT_FALSE(loops.empty());
  for (const Constraint& l : loops) {
    EXPECT_EQ(l.type, Constraint::Type::kDistance);
    EXPECT_EQ(l.source, "wifi");
    // The within bound is recorded for a gaussian closure too (the model has quantiles).
    ASSERT_EQ(l.attributes.size(), 6u);
    EXPECT_EQ(l.attributes[5].first, "model_quantile_m");
    EXPECT_EQ(l.form, DistanceForm::kGaussian);
    EXPECT_NEAR(l.attributes[5].second, 20.0 - 16.0 * l.attributes[0].second, 1e-9);
    EXPECT_EQ(l.attributes[0].first, "similarity");
    const double s = l.attributes[0].second;
    EXPECT_GT(s, 0.7);
    EXPECT_NEAR(l.distance_m, 12.0 - 10.0 * s, 1e-9);
    EXPECT_NEAR(l.sigma_m, std::sqrt(9.0 - 8.0 * s), 1e-9);
    EXPECT_EQ(l.attributes[1].second, l.distance_m);
    EXPECT_EQ(l.attributes[2].second, l.sigma_m);
    EXPECT_GE(l.attributes[3].second, 1.0);                        // num_common.
    EXPECT_NEAR(l.attributes[4].second, l.t_j_s - l.t_i_s, 1e-9);  // Travel = time here.
    EXPECT_GT(l.attributes[4].second, 10.0);
  }
}

TEST(RadioLoops, WithinClosuresCarryTheQuantileBound) {
  const RandomCase c = MakeRandomCase(200, 20, 11);
  RadioLoopOptions o;
  o.min_similarity = 0.7;
  o.thin_cluster_m = 0.0;
  o.max_per_node = 0;
  o.min_travel_m = 10.0;
  o.likelihood = "within";
  o.within_quantile = 0.9;
  const auto loops = DetectRadioLoops(c.set, c.odometry, SimpleModel(), o, nullptr);
  ASSERT_FALSE(loops.empty());
  for (const Constraint& l : loops) {
    EXPECT_EQ(l.form, DistanceForm::kWithin);
    const double s = l.attributes[0].second;
    EXPECT_NEAR(l.distance_m, 20.0 - 16.0 * s, 1e-9);  // The 0.9 quantile at s.
    EXPECT_NEAR(l.sigma_m, std::sqrt(9.0 - 8.0 * s), 1e-9);
    ASSERT_EQ(l.attributes.size(), 6u);
    EXPECT_EQ(l.attributes[5].first, "model_quantile_m");
    EXPECT_NEAR(l.attributes[1].second, 12.0 - 10.0 * s, 1e-9);  // model_mean_m kept.
  }
  o.likelihood = "cauchy";
  EXPECT_THROW(o.Check(), OptionError);
  o.likelihood = "within";
  o.within_quantile = 1.0;
  EXPECT_THROW(o.Check(), OptionError);
}

TEST(RadioLoops, ThinningKeepsTheBest) {
  const RandomCase c = MakeRandomCase(300, 15, 5);
  RadioLoopOptions o;
  o.thin_cluster_m = 0.0;  // No thinning first: every pair above the threshold.
  o.max_per_node = 0;
  o.min_travel_m = 5.0;
  o.min_similarity = 0.5;
  const auto all = DetectRadioLoops(c.set, c.odometry, SimpleModel(), o, nullptr);
  std::map<double, double> best;  // t_i -> best similarity.
  for (const Constraint& l : all) {
    best[l.t_i_s] = std::max(best[l.t_i_s], l.attributes[0].second);
  }
  o.max_per_node = 1;
  RadioLoopStats stats;
  const auto one = DetectRadioLoops(c.set, c.odometry, SimpleModel(), o, &stats);
  ASSERT_EQ(one.size(), best.size());
  for (const Constraint& l : one) EXPECT_EQ(l.attributes[0].second, best[l.t_i_s]);
  EXPECT_EQ(stats.above_similarity, static_cast<long long>(all.size()));
  EXPECT_EQ(stats.accepted, static_cast<long long>(one.size()));
  // Cluster thinning: partners of one i less than 50 m apart along the path collapse.
  o.max_per_node = 0;
  o.thin_cluster_m = 50.0;
  const auto clustered = DetectRadioLoops(c.set, c.odometry, SimpleModel(), o, nullptr);
  EXPECT_LT(clustered.size(), all.size());
  std::map<double, std::vector<double>> partners;
  for (const Constraint& l : clustered) partners[l.t_i_s].push_back(l.t_j_s);
  for (const auto& [ti, js] : partners) {
    for (size_t k = 1; k < js.size(); ++k) EXPECT_GE(js[k] - js[k - 1], 50.0 - 1e-9);
  }
}

TEST(RadioLoops, SyntheticWorldClosuresAreTrue) {
  // Three loops of the rectangle: closures must connect places that are really close.
  const SyntheticWorld w = MakeSyntheticWorld(3, 40, 3.0, 42);
  TrainOptions t;
  t.fingerprint.transform = "offset";
  t.max_path_separation_m = 15.0;
  // Merge the two phones' scans of each second only: fingerprints 1 m apart, so training pairs
  // cover short distances too (with 3 m spacing no training pair could be closer than 3 m).
  t.fingerprint.merge_window_s = 0.5;
  const RadioModel model = TrainRadioModel(w.scans, w.ground_truth, Technology::kWifi, t, "syn");
  const FingerprintSet set = BuildFingerprints(w.scans, Technology::kWifi, model.fingerprint);
  RadioLoopOptions o;
  o.thin_cluster_m = 0.0;  // No thinning: every pair above the threshold.
  o.max_per_node = 0;
  o.min_similarity = 0.9;
  RadioLoopStats stats;
  const auto loops = DetectRadioLoops(set, w.ground_truth, model, o, &stats);
  ASSERT_GT(loops.size(), 50u);
  double sum_err = 0.0;
  int within_3sigma = 0;
  for (const Constraint& l : loops) {
    const Eigen::Vector2d pi = InterpolateAt(w.ground_truth, l.t_i_s)->translation();
    const Eigen::Vector2d pj = InterpolateAt(w.ground_truth, l.t_j_s)->translation();
    const double d = (pi - pj).norm();
    sum_err += std::abs(d - l.distance_m);
    within_3sigma += std::abs(d - l.distance_m) < 3.0 * l.sigma_m;
    EXPECT_LT(d, 15.0);
  }
  std::printf("synthetic closures: %zu, mean |d - mu| %.2f m, %d within 3 sigma\n", loops.size(),
              sum_err / loops.size(), within_3sigma);
  EXPECT_LT(sum_err / loops.size(), 3.0);
  EXPECT_GT(within_3sigma, 0.95 * loops.size());
  EXPECT_GT(stats.candidates_examined, stats.above_similarity);
}

}  // namespace
}  // namespace rs::radio
