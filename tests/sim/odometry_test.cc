#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/core/trajectory.h"
#include "pipeline/sim/odometry.h"
#include "pipeline/sim/route.h"
#include "pipeline/sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace rs {
namespace {

double MeanError(const Trajectory& a, const Trajectory& b, size_t from, size_t to) {
  double sum = 0.0;
  for (size_t i = from; i < to; ++i) {
    sum += (a[i].world_from_robot.translation() - b[i].world_from_robot.translation()).norm();
  }
  return sum / (to - from);
}

TEST(OdometryTest, PerfectEncodersReproduceGroundTruth) {
  const World world = LoadWorld(WorldPath("small"));
  const Trajectory gt = sim::SimulateGroundTruth(world.route);
  OdometryParams perfect;
  perfect.wheel_noise_m_per_sqrt_m = 0.0;
  std::mt19937_64 rng(1);
  const Trajectory odom = sim::SimulateOdometry(gt, perfect, &rng);
  ASSERT_EQ(odom.size(), gt.size());
  // Exact on straight legs and arcs; samples spanning a straight/arc junction are integrated
  // as one constant twist, which leaves sub-millimetre errors.
  for (size_t i = 0; i < gt.size(); ++i) {
    ASSERT_NEAR(odom[i].world_from_robot.x(), gt[i].world_from_robot.x(), 0.01) << i;
    ASSERT_NEAR(odom[i].world_from_robot.y(), gt[i].world_from_robot.y(), 0.01) << i;
    ASSERT_NEAR(NormalizeAngle(odom[i].world_from_robot.theta() - gt[i].world_from_robot.theta()),
                0.0, 0.002)
        << i;
  }
}

TEST(OdometryTest, ScaleErrorScalesDistance) {
  RouteParams route;
  route.waypoints = {{0, 0}, {100, 0}};
  const Trajectory gt = sim::SimulateGroundTruth(route);
  OdometryParams p;
  p.left_scale = p.right_scale = 1.02;
  p.wheel_noise_m_per_sqrt_m = 0.0;
  std::mt19937_64 rng(1);
  const Trajectory odom = sim::SimulateOdometry(gt, p, &rng);
  EXPECT_NEAR(odom.back().world_from_robot.x(), 102.0, 1e-6);
  EXPECT_NEAR(odom.back().world_from_robot.y(), 0.0, 1e-6);
  // A differential scale error turns the robot: (1.0 - 0.999) / 0.5 m = 0.002 rad per metre.
  p.left_scale = 1.0;
  p.right_scale = 0.999;
  const Trajectory turned = sim::SimulateOdometry(gt, p, &rng);
  EXPECT_NEAR(turned.back().world_from_robot.theta(), -0.002 * 100 * 0.9995, 1e-3);
}

TEST(OdometryTest, BuildingDriftGrowsAndIsSubstantial) {
  const World world = LoadWorld(WorldPath("building"));
  const Trajectory gt = sim::SimulateGroundTruth(world.route);
  std::mt19937_64 rng(1);
  const Trajectory odom = sim::SimulateOdometry(gt, world.odometry, &rng);
  ASSERT_EQ(odom.size(), gt.size());
  // Starts on the ground truth.
  EXPECT_NEAR(odom[0].world_from_robot.x(), gt[0].world_from_robot.x(), 1e-12);
  EXPECT_NEAR(odom[0].world_from_robot.theta(), gt[0].world_from_robot.theta(), 1e-12);
  const size_t n = gt.size();
  const double first_tenth = MeanError(gt, odom, 0, n / 10);
  const double last_tenth = MeanError(gt, odom, n - n / 10, n);
  const double mean = MeanError(gt, odom, 0, n);
  EXPECT_LT(first_tenth, 3.0);
  EXPECT_GT(last_tenth, 2.0 * first_tenth);
  // Tuned for the downstream regression: substantial, but not absurd.
  EXPECT_GT(mean, 6.0);
  EXPECT_LT(mean, 30.0);
  const double heading_error = std::abs(
      NormalizeAngle(odom.back().world_from_robot.theta() - gt.back().world_from_robot.theta()));
  EXPECT_LT(heading_error, 1.5);
}

}  // namespace
}  // namespace rs
