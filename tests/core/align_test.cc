#include "pipeline/core/align.h"

#include <gtest/gtest.h>

#include <random>

namespace rs {
namespace {

TEST(AlignSe2Weighted, RecoversATransformAndIgnoresZeroWeights) {
  const Se2 truth(3.0, -2.0, 0.7);
  std::vector<Eigen::Vector2d> from = {{0, 0}, {4, 0}, {1, 3}, {-2, 5}}, to;
  for (const auto& p : from) to.push_back(truth * p);
  to[3] += Eigen::Vector2d(50.0, 0.0);  // An outlier with weight 0.
  const Se2 fit = AlignSe2Weighted(from, to, {1.0, 2.0, 1.0, 0.0});
  EXPECT_NEAR(fit.x(), 3.0, 1e-9);
  EXPECT_NEAR(fit.y(), -2.0, 1e-9);
  EXPECT_NEAR(fit.theta(), 0.7, 1e-9);
  // Unweighted, the outlier moves the fit.
  EXPECT_GT((AlignSe2(from, to).translation() - truth.translation()).norm(), 1.0);
}

TEST(AlignSe2Weighted, TranslationOnlyIsTheDifferenceOfTheWeightedMeans) {
  const std::vector<Eigen::Vector2d> from = {{0, 0}, {2, 0}, {0, 4}};
  const std::vector<Eigen::Vector2d> to = {{1, 1}, {3, 1}, {1, 9}};
  const Se2 shift = AlignSe2Weighted(from, to, {1.0, 1.0, 2.0}, false);
  EXPECT_EQ(shift.theta(), 0.0);
  // Weighted means: from (0.5, 2), to (1.5, 5).
  EXPECT_NEAR(shift.x(), 1.0, 1e-12);
  EXPECT_NEAR(shift.y(), 3.0, 1e-12);
}

TEST(AlignSe2Weighted, UnitWeightsGiveAlignSe2Exactly) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::uniform_real_distribution<double> xy(-20.0, 20.0);
  const Se2 truth(-4.0, 7.5, -2.1);
  std::vector<Eigen::Vector2d> est, ref;
  for (int k = 0; k < 50; ++k) {
    est.emplace_back(xy(rng), xy(rng));
    ref.push_back(truth * est.back() + Eigen::Vector2d(noise(rng), noise(rng)));
  }
  const Se2 a = AlignSe2(est, ref);
  const Se2 b = AlignSe2Weighted(est, ref, std::vector<double>(est.size(), 1.0));
  EXPECT_EQ(a.x(), b.x());  // The same arithmetic: bit-identical.
  EXPECT_EQ(a.y(), b.y());
  EXPECT_EQ(a.theta(), b.theta());
  EXPECT_NEAR(a.x(), -4.0, 0.2);
  EXPECT_NEAR(a.theta(), -2.1, 0.01);
}

TEST(AlignSe2Weighted, DegenerateWeightsGiveTheIdentity) {
  const std::vector<Eigen::Vector2d> from = {{0, 0}, {1, 0}}, to = {{5, 5}, {6, 5}};
  const Se2 none = AlignSe2Weighted(from, to, {0.0, 0.0});
  EXPECT_EQ(none.x(), 0.0);
  EXPECT_EQ(none.theta(), 0.0);
  const Se2 one = AlignSe2Weighted(from, to, {1.0, 0.0});  // Rotation needs two points.
  EXPECT_EQ(one.x(), 0.0);
  const Se2 shift = AlignSe2Weighted(from, to, {1.0, 0.0}, false);  // A shift needs one.
  EXPECT_NEAR(shift.x(), 5.0, 1e-12);
  EXPECT_NEAR(shift.y(), 5.0, 1e-12);
}

}  // namespace
}  // namespace rs
