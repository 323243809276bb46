// DensifyByOdometry: the optimized node poses carried to every odometry pose by the odometry
// increments, with each misclosure spread between nodes, session by session.
#include "pipeline/graph/densify.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/core/trajectory.h"

namespace rs {
namespace {

// An odometry curving at 1 m/s, 10 Hz, from t = 0 to 20 s.
Trajectory Curve() {
  Trajectory odo;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k;
    odo.push_back({t, Se2(10.0 * std::sin(0.1 * t), 10.0 * (1.0 - std::cos(0.1 * t)), 0.1 * t)});
  }
  return odo;
}

void ExpectNear(const Se2& a, const Se2& b) {
  EXPECT_NEAR(a.x(), b.x(), 1e-9);
  EXPECT_NEAR(a.y(), b.y(), 1e-9);
  EXPECT_NEAR(NormalizeAngle(a.theta() - b.theta()), 0.0, 1e-9);
}

TEST(DensifyByOdometry, NodesOnTheOdometryGiveTheOdometryAndKeepOffPoseNodes) {
  const Trajectory odo = Curve();
  // Nodes every 2 s, plus a constraint node between two odometry poses.
  Trajectory nodes;
  for (double t : {0.0, 2.0, 4.0, 6.05, 8.0, 12.0, 20.0})
    nodes.push_back({t, *InterpolateAt(odo, t)});
  const Trajectory dense = DensifyByOdometry(nodes, odo, {});
  ASSERT_EQ(dense.size(), odo.size() + 1);  // 6.05 s is no odometry time.
  EXPECT_TRUE(IsTimeSorted(dense));
  for (const StampedPose& p : dense) ExpectNear(p.world_from_robot, *InterpolateAt(odo, p.t_s));
}

TEST(DensifyByOdometry, EachSessionFollowsItsNodesWithItsOwnOdometryIncrements) {
  const Trajectory odo = Curve();
  const std::vector<double> starts = {10.0};  // Session 1 starts at the pose of t = 10 s.
  const Se2 moved0(3.0, -2.0, 0.4), moved1(-20.0, 5.0, -1.2);
  // Session 1's first node comes after its first odometry poses (carried backwards).
  Trajectory nodes;
  for (double t : {0.0, 5.0, 9.0, 11.5, 15.0, 20.0}) {
    nodes.push_back({t, (t < 10.0 ? moved0 : moved1) * *InterpolateAt(odo, t)});
  }
  const Trajectory dense = DensifyByOdometry(nodes, odo, starts);
  ASSERT_EQ(dense.size(), odo.size());
  for (const StampedPose& p : dense) {
    ExpectNear(p.world_from_robot, (p.t_s < 10.0 ? moved0 : moved1) * *InterpolateAt(odo, p.t_s));
  }
  // A node moved on its own bends the poses between its neighbours, linearly in time from
  // them (the misclosure spread), and no others.
  nodes[1].world_from_robot = Se2(1.0, 0.0, 0.0) * nodes[1].world_from_robot;
  const Trajectory bent = DensifyByOdometry(nodes, odo, starts);
  for (size_t k = 0; k < bent.size(); ++k) {
    const double t = bent[k].t_s;
    const double dx = bent[k].world_from_robot.x() - dense[k].world_from_robot.x();
    const double expected = t < 5.0 ? t / 5.0 : t < 9.0 ? 1.0 - (t - 5.0) / 4.0 : 0.0;
    EXPECT_NEAR(dx, expected, 1e-9) << "t " << t;
    EXPECT_NEAR(bent[k].world_from_robot.y(), dense[k].world_from_robot.y(), 1e-9) << "t " << t;
  }
}

TEST(DensifyByOdometry, PosesOfASessionWithoutNodesAreLeftOut) {
  const Trajectory odo = Curve();
  Trajectory nodes;
  for (double t : {0.0, 4.0, 15.0, 20.0}) nodes.push_back({t, *InterpolateAt(odo, t)});
  // Session 1 is [6, 12) s and has no node.
  const Trajectory dense = DensifyByOdometry(nodes, odo, {6.0, 12.0});
  for (const StampedPose& p : dense) {
    EXPECT_FALSE(p.t_s > 6.0 - 1e-9 && p.t_s < 12.0 - 1e-9) << p.t_s;
  }
  EXPECT_EQ(dense.size(), odo.size() - 60);
}

}  // namespace
}  // namespace rs
