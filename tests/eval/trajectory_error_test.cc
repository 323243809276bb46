#include "pipeline/eval/trajectory_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace rs {
namespace {

TEST(ErrorStats, PopulationStdAndMedian) {
  const ErrorStats s = ComputeErrorStats({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4.0));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // Population; the sample std would be 1.291.
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(ComputeErrorStats({5.0, 1.0, 2.0}).median, 2.0);
  EXPECT_EQ(ComputeErrorStats({}).n, 0);
}

TEST(Association, NearestTimestampWithinTolerance) {
  Trajectory ref, est;
  for (int k = 0; k <= 10; ++k) ref.push_back({1.0 * k, Se2(k, 0, 0)});
  // Estimate offsets: 0.02 s, 0.04 s, 0.2 s (too far), -0.03 s.
  for (double t : {0.02, 1.04, 2.2, 2.97}) est.push_back({t, Se2()});
  const Association a = AssociateByTime(ref, est, 0.05);
  EXPECT_EQ(a.estimate, (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(a.reference, (std::vector<int>{0, 1, 3}));
  // The shorter trajectory drives the association (here the reference).
  const Association b = AssociateByTime(est, ref, 0.05);
  EXPECT_EQ(b.reference, (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(b.estimate, (std::vector<int>{0, 1, 3}));
  EXPECT_TRUE(AssociateByTime(ref, {}, 1.0).reference.empty());
}

Trajectory Curve() {
  Trajectory t;
  for (int k = 0; k < 50; ++k) {
    const double s = 0.2 * k;
    t.push_back({0.5 * k, Se2(s * 3.0, std::sin(s) * 4.0, 0.1 * s)});
  }
  return t;
}

TEST(Alignment, Se2UmeyamaRecoversKnownTransform) {
  const Trajectory ref = Curve();
  const Se2 ref_from_est(3.0, -2.0, 0.7);
  Trajectory est;
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (const StampedPose& p : ref) {
    const Se2 e = ref_from_est.Inverse() * p.world_from_robot;
    est.push_back({p.t_s, Se2(e.x() + noise(rng), e.y() + noise(rng), e.theta())});
  }
  const AteResult aligned = ComputeAte(ref, est, 0.01, "se2");
  EXPECT_NEAR(aligned.reference_from_estimate.x(), 3.0, 0.01);
  EXPECT_NEAR(aligned.reference_from_estimate.y(), -2.0, 0.01);
  EXPECT_NEAR(aligned.reference_from_estimate.theta(), 0.7, 0.002);
  EXPECT_LT(aligned.translation_m.rmse, 0.03);
  EXPECT_LT(aligned.rotation_rad.max, 0.003);
  const AteResult raw = ComputeAte(ref, est, 0.01, "none");
  EXPECT_GT(raw.translation_m.rmse, 2.0);
  EXPECT_EQ(raw.num_matched, 50);
  EXPECT_THROW(ComputeAte(ref, est, 0.01, "sim3"), std::invalid_argument);
}

TEST(Ate, ConstantOffsetGivesThatError) {
  const Trajectory ref = Curve();
  Trajectory est = ref;
  for (StampedPose& p : est)
    p.world_from_robot =
        Se2(p.world_from_robot.x() + 0.3, p.world_from_robot.y() - 0.4, p.world_from_robot.theta());
  const AteResult r = ComputeAte(ref, est, 0.01, "none");
  EXPECT_NEAR(r.translation_m.rmse, 0.5, 1e-12);
  EXPECT_NEAR(r.translation_m.std, 0.0, 1e-12);
  EXPECT_NEAR(ComputeAte(ref, est, 0.01, "se2").translation_m.rmse, 0.0, 1e-9);
}

TEST(Rpe, RigidMotionIsFreeAndScaleErrorIsMeasured) {
  Trajectory ref, rigid, scaled;
  const Se2 offset(10.0, 5.0, 1.0);
  for (int k = 0; k <= 20; ++k) {
    const Se2 pose(1.0 * k, 0.0, 0.0);
    ref.push_back({1.0 * k, pose});
    rigid.push_back({1.0 * k, offset * pose});
    scaled.push_back({1.0 * k, Se2(1.1 * k, 0.0, 0.0)});
  }
  const RpeResult r = ComputeRpe(ref, rigid, 0.01, 5, "frames");
  EXPECT_EQ(r.num_pairs, 4);
  EXPECT_NEAR(r.translation_m.max, 0.0, 1e-9);
  const RpeResult s = ComputeRpe(ref, scaled, 0.01, 5, "frames");
  EXPECT_NEAR(s.translation_m.rmse, 0.5, 1e-9);
  EXPECT_NEAR(s.rotation_rad.max, 0.0, 1e-12);
  // 5 m of estimated path: ids at poses 5, 10, 15, 20 (5.5 m each) of the scaled estimate;
  // as evo, the first pose is no id, so 3 pairs (the frames rule above has 4).
  const RpeResult m = ComputeRpe(ref, scaled, 0.01, 5.0, "m");
  EXPECT_EQ(m.num_pairs, 3);
  EXPECT_NEAR(m.translation_m.mean, 0.5, 1e-9);
  // A heading error of 0.1 rad in the estimate's relative motion.
  Trajectory turned = ref;
  for (int k = 0; k <= 20; ++k) turned[k].world_from_robot = Se2(1.0 * k, 0.0, 0.1 * k);
  const RpeResult t = ComputeRpe(ref, turned, 0.01, 1, "frames");
  EXPECT_EQ(t.num_pairs, 20);
  EXPECT_NEAR(t.rotation_rad.mean, 0.1, 1e-12);
}

}  // namespace
}  // namespace rs
