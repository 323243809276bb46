#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <fstream>

#include "pipeline/core/error.h"
#include "pipeline/io/atomic_file.h"
#include "pipeline/radio/model.h"
#include "synthetic_world.h"
#include "tests/io/test_util.h"

namespace rs::radio {
namespace {

std::vector<TrainingPair> Repeat(double s, double d, int n) {
  return std::vector<TrainingPair>(n, TrainingPair{0, 1, s, d});
}

TEST(Model, PoolingAndIsotonicFitByHand) {
  std::vector<TrainingPair> pairs;
  for (auto p : {Repeat(0.12, 10.0, 20), Repeat(0.52, 4.0, 20), Repeat(0.57, 6.0, 20),
                 Repeat(0.92, 1.0, 20)}) {
    pairs.insert(pairs.end(), p.begin(), p.end());
  }
  TrainOptions o;
  o.fingerprint.transform = "offset";
  o.max_path_separation_m = 15.0;
  o.min_bin_count = 20;
  o.min_sigma_m = 0.5;
  const RadioModel m = FitRadioModel(pairs, o, Technology::kWifi, "test");
  ASSERT_EQ(m.bins.size(), 20u);
  EXPECT_EQ(m.bins[2].count, 20);
  EXPECT_DOUBLE_EQ(m.bins[2].mean_d_m, 10.0);
  EXPECT_DOUBLE_EQ(m.bins[10].mean_d_m, 4.0);
  EXPECT_DOUBLE_EQ(m.bins[11].mean_d_m, 6.0);
  ASSERT_EQ(m.lookup.size(), 4u);
  // 4 m at s = 0.52 and 6 m at s = 0.57 violate monotonicity: PAVA pools them to 5 m.
  EXPECT_NEAR(m.lookup[0].mean_d_m, 10.0, 1e-12);
  EXPECT_NEAR(m.lookup[1].mean_d_m, 5.0, 1e-12);
  EXPECT_NEAR(m.lookup[2].mean_d_m, 5.0, 1e-12);
  EXPECT_NEAR(m.lookup[3].mean_d_m, 1.0, 1e-12);
  // Pooled pools keep their spread about the fitted mean: (20 * 1^2) / 19.
  EXPECT_NEAR(m.lookup[1].var_d_m2, 20.0 / 19.0, 1e-12);
  // Zero-spread pools get the floor min_sigma^2.
  EXPECT_NEAR(m.lookup[0].var_d_m2, 0.25, 1e-12);
  // Interpolation between knots at s = 0.12 (10 m) and 0.52 (5 m), clamping outside.
  EXPECT_NEAR(m.Mean(0.32), 7.5, 1e-9);
  EXPECT_NEAR(m.Mean(0.0), 10.0, 1e-12);
  EXPECT_NEAR(m.Mean(1.0), 1.0, 1e-12);
  EXPECT_NEAR(m.Mean(0.745), 3.0, 1e-9);

  // Sparse bins pool: with min_bin_count 30, {0.92, 0.57} and {0.52, 0.12} form the pools.
  o.min_bin_count = 30;
  const RadioModel sparse = FitRadioModel(pairs, o, Technology::kWifi, "test");
  ASSERT_EQ(sparse.lookup.size(), 2u);
  EXPECT_NEAR(sparse.lookup[0].s, 0.32, 1e-12);
  EXPECT_NEAR(sparse.lookup[0].mean_d_m, 7.0, 1e-12);
  EXPECT_NEAR(sparse.lookup[1].mean_d_m, 3.5, 1e-12);

  o.min_bin_count = 100;
  EXPECT_THROW(FitRadioModel(pairs, o, Technology::kWifi, "test"), InputError);
}

TEST(Model, DistanceQuantilesByHand) {
  // s = 0.92: d = 1, 2, ..., 21 m; s = 0.52: d = 0.5 m twenty times (a narrower bin).
  std::vector<TrainingPair> pairs = Repeat(0.52, 0.5, 20);
  for (int k = 1; k <= 21; ++k) pairs.push_back(TrainingPair{0, 1, 0.92, static_cast<double>(k)});
  TrainOptions o;
  o.min_bin_count = 20;
  const RadioModel m = FitRadioModel(pairs, o, Technology::kWifi, "test");
  ASSERT_EQ(m.quantile_levels, ModelQuantileLevels());
  const std::vector<double> levels = {0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.95};
  ASSERT_EQ(m.quantile_levels, levels);
  // Type 7 quantiles of 1..21: 1 + 20 q.
  const ModelBin& high = m.bins[18];
  ASSERT_EQ(high.count, 21);
  ASSERT_EQ(high.d_quantiles_m.size(), levels.size());
  for (size_t l = 0; l < levels.size(); ++l) {
    EXPECT_NEAR(high.d_quantiles_m[l], 1.0 + 20.0 * levels[l], 1e-12);
  }
  EXPECT_TRUE(m.bins[0].d_quantiles_m.empty());  // Empty bin.
  ASSERT_EQ(m.lookup.size(), 2u);
  EXPECT_NEAR(m.lookup[1].d_quantiles_m[5], 19.0, 1e-12);
  // The low-similarity knot's quantiles (all 0.5 m) are raised to the envelope of the
  // higher-similarity knot: a quantile never grows with similarity.
  EXPECT_NEAR(m.lookup[0].d_quantiles_m[3], 11.0, 1e-12);
  // Between levels 0.75 (16 m) and 0.9 (19 m); between knots; clamped beyond the levels.
  EXPECT_NEAR(m.Quantile(0.92, 0.8), 17.0, 1e-9);
  EXPECT_NEAR(m.Quantile(0.99, 0.99), 20.0, 1e-9);
  EXPECT_NEAR(m.Quantile(0.72, 0.5), 11.0, 1e-9);
  RadioModel v1 = m;
  v1.quantile_levels.clear();
  EXPECT_THROW(v1.Quantile(0.9, 0.9), std::logic_error);
}

TEST(Model, TrainingPairsFollowOdometryBand) {
  const SyntheticWorld w = MakeSyntheticWorld(1, 10, 2.0, 7);
  FingerprintOptions fo;
  fo.transform = "offset";  // The paper's transform, as the expected values assume.
  const FingerprintSet set = BuildFingerprints(w.scans, Technology::kWifi, fo);
  const auto pairs = TrainingPairs(set.fingerprints, w.ground_truth, 10.0);
  ASSERT_FALSE(pairs.empty());
  const auto at = LocateOnOdometry(set.fingerprints, w.ground_truth);
  long long brute = 0;
  for (size_t i = 0; i < at.size(); ++i) {
    for (size_t j = i + 1; j < at.size(); ++j) {
      if (at[i] && at[j] && at[j]->travelled_m - at[i]->travelled_m < 10.0) ++brute;
    }
  }
  EXPECT_EQ(static_cast<long long>(pairs.size()), brute);
  for (const TrainingPair& p : pairs) {
    EXPECT_LT(p.i, p.j);
    EXPECT_LE(p.distance_m, 10.0 + 1e-9);  // Euclidean <= path length.
  }
  // A segment start (unmeasured motion) in the middle: no pair straddles it, and no
  // fingerprint between the last pose before it and the start is located (never interpolated
  // across a session start).
  const double t_cut = set.fingerprints[set.fingerprints.size() / 2].t_s;
  const Trajectory& odo = w.ground_truth;
  const auto at_cut = std::lower_bound(odo.begin(), odo.end(), t_cut,
                                       [](const StampedPose& p, double t) { return p.t_s < t; });
  const double cut = at_cut->t_s, before_cut = (at_cut - 1)->t_s;
  const auto in_gap = [&](int n) {
    return set.fingerprints[n].t_s > before_cut && set.fingerprints[n].t_s < cut;
  };
  const auto split = TrainingPairs(set.fingerprints, w.ground_truth, 10.0, {cut});
  long long dropped = 0;
  for (const TrainingPair& p : pairs) {
    const bool before_i = set.fingerprints[p.i].t_s < cut,
               before_j = set.fingerprints[p.j].t_s < cut;
    dropped += before_i != before_j || in_gap(p.i) || in_gap(p.j) ? 1 : 0;
  }
  EXPECT_GT(dropped, 0);
  EXPECT_EQ(static_cast<long long>(split.size()), static_cast<long long>(pairs.size()) - dropped);
  for (const TrainingPair& p : split) {
    EXPECT_EQ(set.fingerprints[p.i].t_s < cut, set.fingerprints[p.j].t_s < cut);
    EXPECT_FALSE(in_gap(p.i) || in_gap(p.j));
  }
}

TEST(Model, LocateOnOdometryNeverInterpolatesAcrossASessionStart) {
  // Session 0 ends at 2 s at x = 2 m; session 1 starts at 10 s at x = 50 m in its own frame.
  const Trajectory odo = {
      {0.0, Se2()}, {2.0, Se2(2, 0, 0)}, {10.0, Se2(50, 0, 0)}, {12.0, Se2(52, 0, 0)}};
  std::vector<Fingerprint> fps(4);
  fps[0].t_s = 1.0;
  fps[1].t_s = 6.0;  // Taken before session 1's odometry started.
  fps[2].t_s = 10.0;
  fps[3].t_s = 11.0;
  const auto plain = LocateOnOdometry(fps, odo);
  ASSERT_TRUE(plain[1].has_value());  // One odometry: interpolated, x = 26 m.
  EXPECT_NEAR(plain[1]->world_from_robot.x(), 26.0, 1e-9);
  const auto at = LocateOnOdometry(fps, odo, {10.0});
  EXPECT_FALSE(at[1].has_value());
  ASSERT_TRUE(at[0] && at[2] && at[3]);
  EXPECT_NEAR(at[0]->world_from_robot.x(), 1.0, 1e-9);
  EXPECT_NEAR(at[2]->world_from_robot.x(), 50.0, 1e-9);
  EXPECT_NEAR(at[3]->world_from_robot.x(), 51.0, 1e-9);
}

TEST(Model, LocateOnOdometryPlacesScansNearASessionEndAtThatEnd) {
  // As above: session 0 ends at 2 s (x = 2 m), session 1 starts at 10 s (x = 50 m).
  const Trajectory odo = {
      {0.0, Se2()}, {2.0, Se2(2, 0, 0)}, {10.0, Se2(50, 0, 0)}, {12.0, Se2(52, 0, 0)}};
  std::vector<Fingerprint> fps(3);
  fps[0].t_s = 2.5;  // Half a second after session 0's last pose.
  fps[1].t_s = 6.0;  // Mid-gap: 4 s from either end.
  fps[2].t_s = 9.2;  // 0.8 s before session 1's first pose.
  const auto at = LocateOnOdometry(fps, odo, {10.0}, 1.0);
  ASSERT_TRUE(at[0] && at[2]);
  EXPECT_FALSE(at[1].has_value());
  EXPECT_NEAR(at[0]->t_s, 2.0, 1e-12);
  EXPECT_NEAR(at[0]->world_from_robot.x(), 2.0, 1e-9);
  EXPECT_NEAR(at[0]->travelled_m, 2.0, 1e-9);
  EXPECT_NEAR(at[2]->t_s, 10.0, 1e-12);
  EXPECT_NEAR(at[2]->world_from_robot.x(), 50.0, 1e-9);
  // A tolerance of 0 leaves out everything in the gap.
  const auto strict = LocateOnOdometry(fps, odo, {10.0}, 0.0);
  EXPECT_FALSE(strict[0] || strict[1] || strict[2]);
}

TEST(Model, SyntheticWorldGivesDistanceFallingWithSimilarity) {
  const SyntheticWorld w = MakeSyntheticWorld(3, 40, 3.0, 42);
  TrainOptions o;
  o.fingerprint.transform = "offset";
  o.max_path_separation_m = 20.0;
  const RadioModel m = TrainRadioModel(w.scans, w.ground_truth, Technology::kWifi, o, "synthetic");
  EXPECT_GT(m.num_fingerprints, 100);
  EXPECT_GT(m.num_pairs, 500);
  ASSERT_GE(m.lookup.size(), 4u);
  for (size_t k = 1; k < m.lookup.size(); ++k) {
    EXPECT_GT(m.lookup[k].s, m.lookup[k - 1].s);
    EXPECT_LE(m.lookup[k].mean_d_m, m.lookup[k - 1].mean_d_m);
  }
  // The raw bins (before the isotonic fit) already fall with similarity: count-weighted
  // correlation between bin similarity and bin mean distance is strongly negative.
  double n = 0, ms = 0, md = 0;
  for (const ModelBin& b : m.bins)
    n += b.count, ms += b.count * b.mean_s, md += b.count * b.mean_d_m;
  ms /= n, md /= n;
  double cov = 0, vs = 0, vd = 0;
  for (const ModelBin& b : m.bins) {
    cov += b.count * (b.mean_s - ms) * (b.mean_d_m - md);
    vs += b.count * (b.mean_s - ms) * (b.mean_s - ms);
    vd += b.count * (b.mean_d_m - md) * (b.mean_d_m - md);
  }
  EXPECT_LT(cov / std::sqrt(vs * vd), -0.8);
  // Very similar fingerprints are close, dissimilar ones far.
  EXPECT_LT(m.Mean(0.97), 3.5);
  EXPECT_GT(m.Mean(0.5), 8.0);
  EXPECT_GT(m.Mean(0.5) - m.Mean(0.9), 4.0);
  EXPECT_GE(std::sqrt(m.Variance(0.97)), o.min_sigma_m);

  // Per-bin distance quantiles are those of the bin's training pairs.
  const FingerprintSet set = BuildFingerprints(w.scans, Technology::kWifi, o.fingerprint);
  const auto pairs = TrainingPairs(set.fingerprints, w.ground_truth, o.max_path_separation_m);
  int checked = 0;
  for (const ModelBin& b : m.bins) {
    if (b.count < 20) continue;
    std::vector<double> d;
    for (const TrainingPair& p : pairs) {
      if (p.similarity >= b.s_lo && (p.similarity < b.s_hi || b.s_hi == 1.0)) {
        d.push_back(p.distance_m);
      }
    }
    ASSERT_EQ(static_cast<int>(d.size()), b.count);
    std::sort(d.begin(), d.end());
    const double h = 0.5 * (d.size() - 1);
    const size_t lo = static_cast<size_t>(h);
    const double median = d[lo] + (h - lo) * (d[std::min(lo + 1, d.size() - 1)] - d[lo]);
    EXPECT_NEAR(b.d_quantiles_m[3], median, 1e-9);
    EXPECT_LE(b.d_quantiles_m.back(), d.back());
    EXPECT_GE(b.d_quantiles_m.front(), d.front());
    ++checked;
  }
  EXPECT_GE(checked, 5);
  // The 0.9 quantile lies above the mean and falls with similarity, like the mean.
  EXPECT_GT(m.Quantile(0.9, 0.9), m.Mean(0.9));
  EXPECT_GT(m.Quantile(0.5, 0.9), m.Quantile(0.9, 0.9));
}

TEST(Model, NoScansOfTheTechnologyIsAnInputError) {
  const SyntheticWorld w = MakeSyntheticWorld(1, 10, 2.0, 3);  // WiFi only.
  EXPECT_THROW(TrainRadioModel(w.scans, w.ground_truth, Technology::kLte, TrainOptions(), "x"),
               InputError);
  EXPECT_THROW(TrainRadioModel(w.scans, {}, Technology::kWifi, TrainOptions(), "x"), InputError);
}

TEST(ModelIo, RoundTripAndRejection) {
  SyntheticWorld w = MakeSyntheticWorld(2, 20, 3.0, 5);
  for (RadioScan& s : w.scans) s.technology = Technology::kLte;
  TrainOptions o;
  o.max_path_separation_m = 15.0;
  o.fingerprint.transform = "linear";
  o.fingerprint.merge_window_s = 1.0;
  const RadioModel m = TrainRadioModel(w.scans, w.ground_truth, Technology::kLte, o, "synthetic");
  const std::string dir = TestDir();
  Provenance prov;
  prov.tool = "radio_test";
  WriteRadioModelJson(dir + "/model.json", m, prov);
  const RadioModel r = ReadRadioModelJson(dir + "/model.json");
  EXPECT_EQ(r.technology, Technology::kLte);
  EXPECT_EQ(r.fingerprint.transform, "linear");
  EXPECT_EQ(r.fingerprint.merge_window_s, 1.0);
  EXPECT_EQ(r.num_pairs, m.num_pairs);
  ASSERT_EQ(r.bins.size(), m.bins.size());
  ASSERT_EQ(r.lookup.size(), m.lookup.size());
  for (size_t k = 0; k < m.lookup.size(); ++k) {
    EXPECT_EQ(r.lookup[k].s, m.lookup[k].s);
    EXPECT_EQ(r.lookup[k].mean_d_m, m.lookup[k].mean_d_m);
    EXPECT_EQ(r.lookup[k].var_d_m2, m.lookup[k].var_d_m2);
  }
  for (size_t k = 0; k < m.bins.size(); ++k) EXPECT_EQ(r.bins[k].var_d_m2, m.bins[k].var_d_m2);
  for (double s : {0.0, 0.33, 0.71, 0.9, 1.0}) EXPECT_EQ(r.Mean(s), m.Mean(s));
  for (double s : {0.0, 0.33, 0.71, 0.9, 1.0}) EXPECT_EQ(r.Quantile(s, 0.9), m.Quantile(s, 0.9));
  // Same model, same bytes.
  WriteRadioModelJson(dir + "/again.json", r, prov);
  EXPECT_EQ(ReadFileToString(dir + "/model.json"), ReadFileToString(dir + "/again.json"));

  std::string text = ReadFileToString(dir + "/model.json");
  auto corrupt = [&](const std::string& from, const std::string& to) {
    std::string bad = text;
    const size_t at = bad.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    bad.replace(at, from.size(), to);
    WriteText(dir + "/bad.json", bad);
    EXPECT_THROW(ReadRadioModelJson(dir + "/bad.json"), InputError) << to;
  };
  corrupt("\"radioslam.radio_model\"", "\"radioslam.trajectory\"");
  corrupt("\"technology\": \"lte\"", "\"technology\": \"bluetooth\"");
  corrupt("\"transform\": \"linear\"", "\"transform\": \"db\"");
  corrupt("\"lookup\":", "\"lookup_\":");
  corrupt("\"var_d_m2\":", "\"var_d_m2\": -1, \"x\":");
  corrupt("\"quantile_levels\": [", "\"quantile_levels\": [1.5, ");
  corrupt("\"d_quantiles_m\": [", "\"d_quantiles_m\": [-1, ");
  corrupt("\"quantile_levels\":", "\"levels\":");
  // A v1 file (no quantiles) still reads, without quantiles.
  std::string v1 = text;
  v1.replace(v1.find("\"schema_version\": 2"), 19, "\"schema_version\": 1");
  WriteText(dir + "/v1.json", v1);
  EXPECT_TRUE(ReadRadioModelJson(dir + "/v1.json").quantile_levels.empty());
  WriteText(dir + "/bad.json", "{\"schema\": ");
  EXPECT_THROW(ReadRadioModelJson(dir + "/bad.json"), InputError);
  // A stage on one technology reads only a model of it.
  EXPECT_EQ(ReadRadioModelJson(dir + "/model.json", Technology::kLte).num_pairs, m.num_pairs);
  try {
    ReadRadioModelJson(dir + "/model.json", Technology::kWifi);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir + "/model.json");
    EXPECT_STREQ(e.what(), (dir + "/model.json: technology: the model is for lte, the stage runs "
                                  "on wifi")
                               .c_str());
  }
}

}  // namespace
}  // namespace rs::radio
