#include "pipeline/eval/outliers.h"

#include <gtest/gtest.h>

#include "pipeline/core/trajectory.h"

namespace rs {
namespace {

// Ground truth along x at 1 m/s for 100 s; closures between t and t + 50 claim 0.5 m (they
// are all false by truth, which does not matter to the injector).
Trajectory Line() {
  Trajectory t;
  for (int k = 0; k <= 100; ++k) t.push_back({double(k), Se2(k, 0, 0)});
  return t;
}

std::vector<Constraint> Closures(int n) {
  std::vector<Constraint> out;
  for (int k = 0; k < n; ++k) {
    Constraint c;
    c.type = Constraint::Type::kDistance;
    c.t_i_s = k;
    c.t_j_s = k + 50;
    c.distance_m = 0.5 + 0.01 * k;
    c.sigma_m = 1.0;
    c.source = "wifi";
    c.attributes = {{"similarity", 0.85 + 0.01 * k}};
    out.push_back(c);
  }
  return out;
}

double Attr(const Constraint& c, const std::string& key) {
  for (const auto& [k, v] : c.attributes) {
    if (k == key) return v;
  }
  return -1.0;
}

TEST(InjectOutliers, RateLabelsDistanceAndCopiedMeasurement) {
  const Trajectory gt = Line();
  const auto in = Closures(40);
  InjectOutliersOptions o;
  o.rate = 0.2;  // 40 true -> 10 false, a fifth of 50.
  const auto out = InjectOutliers(in, gt, o);
  ASSERT_EQ(out.size(), 50u);
  for (size_t k = 0; k < 40; ++k) EXPECT_EQ(Attr(out[k], kInjectedAttribute), -1.0);
  for (size_t k = 40; k < 50; ++k) {
    const Constraint& c = out[k];
    EXPECT_EQ(Attr(c, kInjectedAttribute), 1.0);
    EXPECT_LT(c.t_i_s, c.t_j_s);
    EXPECT_GT(std::abs(c.t_j_s - c.t_i_s), 10.0);  // True distance = time difference here.
    // Copied from a closure with similarity in [0.9, 0.99]: k in [5, 14].
    const double s = Attr(c, "similarity");
    EXPECT_GE(s, 0.9 - 1e-9);
    EXPECT_LE(s, 0.99 + 1e-9);
    EXPECT_NEAR(c.distance_m, 0.5 + 0.01 * std::lround((s - 0.85) / 0.01), 1e-9);
  }
  // Same seed, same output; another seed, other pairs.
  const auto again = InjectOutliers(in, gt, o);
  o.seed = 2;
  const auto other = InjectOutliers(in, gt, o);
  int same = 0, differ = 0;
  for (size_t k = 40; k < 50; ++k) {
    same += again[k].t_i_s == out[k].t_i_s && again[k].t_j_s == out[k].t_j_s;
    differ += other[k].t_i_s != out[k].t_i_s || other[k].t_j_s != out[k].t_j_s;
  }
  EXPECT_EQ(same, 10);
  EXPECT_GT(differ, 5);
  o.rate = 0.5;
  EXPECT_EQ(InjectOutliers(in, gt, o).size(), 80u);
  o.rate = 0.0;
  EXPECT_EQ(InjectOutliers(in, gt, o).size(), 40u);
  EXPECT_THROW(InjectOutliers({}, gt, InjectOutliersOptions{}), std::invalid_argument);
}

TEST(InjectOutliers, NoPairFarEnoughInjectsNothing) {
  InjectOutliersOptions o;
  o.min_true_distance_m = 1000.0;
  EXPECT_EQ(InjectOutliers(Closures(10), Line(), o).size(), 10u);
}

TEST(ScoreRejection, PrecisionRecallAgainstLabelsAndTruth) {
  const Trajectory gt = Line();
  auto c = [](double ti, double tj, double d, bool injected, double w) {
    Constraint x;
    x.type = Constraint::Type::kDistance;
    x.t_i_s = ti;
    x.t_j_s = tj;
    x.distance_m = d;
    x.attributes = {{"robust_weight", w}};
    if (injected) x.attributes.emplace_back(kInjectedAttribute, 1.0);
    return x;
  };
  const std::vector<Constraint> d = {
      c(0, 1, 1.0, false, 1.0),    // true, kept
      c(0, 2, 2.0, false, 0.0),    // true, rejected
      c(0, 40, 1.0, true, 0.0),    // injected, rejected
      c(0, 60, 1.0, true, 1.0),    // injected, kept
      c(10, 30, 1.0, false, 0.0),  // false by truth (20 m vs 1 m), not injected, rejected
  };
  const RejectionScore s = ScoreRejection(d, gt, 10.0);
  EXPECT_EQ(s.num_closures, 5);
  EXPECT_EQ(s.num_rejected, 3);
  EXPECT_EQ(s.num_injected, 2);
  EXPECT_EQ(s.injected_rejected, 1);
  EXPECT_EQ(s.num_false_truth, 3);
  EXPECT_EQ(s.false_truth_rejected, 2);
  EXPECT_NEAR(s.precision_labels, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.recall_labels, 0.5, 1e-12);
  EXPECT_NEAR(s.precision_truth, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.recall_truth, 2.0 / 3.0, 1e-12);
}

}  // namespace
}  // namespace rs
