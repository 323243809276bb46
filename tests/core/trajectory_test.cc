#include "pipeline/core/trajectory.h"

#include <gtest/gtest.h>

namespace rs {
namespace {

Trajectory Line() {
  Trajectory t;
  for (int i = 0; i <= 10; ++i) t.push_back({1.0 * i, Se2(0.5 * i, 0.0, 0.0)});
  return t;
}

TEST(Trajectory, InterpolatesBetweenPoses) {
  const auto p = InterpolateAt(Line(), 2.5);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x(), 1.25, 1e-12);
  EXPECT_FALSE(InterpolateAt(Line(), -0.1).has_value());
  EXPECT_FALSE(InterpolateAt(Line(), 10.1).has_value());
  EXPECT_TRUE(InterpolateAt(Line(), 10.0).has_value());
}

TEST(Trajectory, NeverInterpolatesAcrossASessionStart) {
  // Session 1 starts at the pose of t = 6 s; poses at 5 and 6 s lie in different frames.
  Trajectory t = Line();
  t.erase(t.begin() + 5);  // Session 0 ends at 4 s (a gap before 6 s).
  const std::vector<double> starts = {6.0};
  EXPECT_TRUE(InterpolateAt(t, 5.0).has_value());            // The plain lookup bridges the gap ...
  EXPECT_FALSE(PoseInSessions(t, 5.0, starts).has_value());  // ... this one does not.
  EXPECT_TRUE(BetweenSessions(t, starts, 4.5));
  EXPECT_FALSE(BetweenSessions(t, starts, 4.0));  // A pose of session 0 ...
  EXPECT_FALSE(BetweenSessions(t, starts, 6.0));  // ... and session 1's first pose.
  EXPECT_FALSE(BetweenSessions(t, starts, 3.5));
  EXPECT_FALSE(BetweenSessions(t, {}, 4.5));
  EXPECT_NEAR(PoseInSessions(t, 6.5, starts)->x(), 3.25, 1e-12);
  EXPECT_NEAR(PoseInSessions(t, 6.0, starts)->x(), 3.0, 1e-12);
}

// LocateInSessions (one search of the trajectory) agrees with BetweenSessions (its own search)
// at every time on a 1 ms grid over three sessions, poses included.
TEST(Trajectory, LocateInSessionsSnapsExactlyWhereBetweenSessions) {
  Trajectory t = Line();
  t.erase(t.begin() + 7, t.begin() + 9);  // Sessions [0, 6], [9, 10] ...
  t.erase(t.begin() + 3);  // ... and a gap inside session 0, which is no session gap.
  const std::vector<double> starts = {9.0};
  int snapped = 0, interpolated = 0;
  for (int k = -100; k <= 10100; ++k) {
    const double t_s = 1e-3 * k;
    const auto point = LocateInSessions(t, t_s, starts, 10.0);
    if (t_s < -1e-6 || t_s > 10.0 + 1e-6) {
      EXPECT_FALSE(point.has_value()) << t_s;
      continue;
    }
    ASSERT_TRUE(point.has_value()) << t_s;
    EXPECT_EQ(point->snapped, BetweenSessions(t, starts, t_s)) << t_s;
    (point->snapped ? snapped : interpolated)++;
  }
  EXPECT_EQ(snapped, 2999);  // (6, 9) s open, on the grid, less the 1e-6 s tolerance.
  EXPECT_EQ(interpolated, 10001 - 2999);
}

TEST(Trajectory, SnapsATimeInASessionGapToTheNearerSessionEnd) {
  // Session 0 ends at 4 s (x = 2 m); session 1 starts at 8 s (x = 4 m in its own frame).
  Trajectory t = Line();
  t.erase(t.begin() + 5, t.begin() + 8);
  const std::vector<double> starts = {8.0};
  const auto after_end = LocateInSessions(t, 4.5, starts, 1.0);  // 0.5 s after session 0's end.
  ASSERT_TRUE(after_end.has_value());
  EXPECT_TRUE(after_end->snapped);
  EXPECT_EQ(after_end->a, 4u);
  EXPECT_EQ(after_end->b, 4u);
  EXPECT_EQ(after_end->t_s, 4.0);
  EXPECT_EQ(PoseAt(t, *after_end).x(), 2.0);
  const auto before_start = PoseInSessions(t, 7.2, starts, 1.0);  // 0.8 s before session 1.
  ASSERT_TRUE(before_start.has_value());
  EXPECT_EQ(before_start->x(), 4.0);
  EXPECT_FALSE(PoseInSessions(t, 6.0, starts, 1.0).has_value());  // 2 s from either end.
  EXPECT_FALSE(PoseInSessions(t, 4.5, starts, 0.4).has_value());  // Beyond the tolerance.
  EXPECT_FALSE(PoseInSessions(t, 4.5, starts).has_value());       // No snap by default.
  // Inside a session: interpolated, not snapped; at a pose's own time: that pose exactly.
  const auto inside = LocateInSessions(t, 8.5, starts, 1.0);
  ASSERT_TRUE(inside.has_value());
  EXPECT_FALSE(inside->snapped);
  EXPECT_EQ(inside->a, 5u);
  EXPECT_EQ(inside->b, 6u);
  EXPECT_NEAR(inside->alpha, 0.5, 1e-12);
  EXPECT_NEAR(PoseAt(t, *inside).x(), 4.25, 1e-12);
  const Trajectory turning = {{0.0, Se2(0, 0, 0.3)}, {1.0, Se2(1.1, 0.7, 2.9)}};
  // At a later pose's own time: alpha 1 (the interpolation InterpolateAt always gave).
  const auto at_pose = LocateInSessions(turning, 1.0, {});
  ASSERT_TRUE(at_pose.has_value());
  EXPECT_EQ(at_pose->a, 0u);
  EXPECT_EQ(at_pose->b, 1u);
  EXPECT_EQ(at_pose->alpha, 1.0);
  EXPECT_NEAR(PoseAt(turning, *at_pose).theta(), turning[1].world_from_robot.theta(), 1e-12);
  // Without sessions it is InterpolateAt: the gap is bridged.
  EXPECT_NEAR(PoseInSessions(t, 6.0, {}, 1.0)->x(), 3.0, 1e-12);
  EXPECT_FALSE(LocateInSessions(Trajectory(), 1.0, starts, 1.0).has_value());
  EXPECT_FALSE(LocateInSessions(t, 11.0, starts, 5.0).has_value());  // After the last pose.
}

TEST(Trajectory, NearestIndexPicksClosestTime) {
  EXPECT_EQ(NearestIndex(Line(), 2.4), 2);
  EXPECT_EQ(NearestIndex(Line(), 2.6), 3);
  EXPECT_EQ(NearestIndex(Line(), -5.0), 0);
  EXPECT_EQ(NearestIndex(Line(), 50.0), 10);
  EXPECT_EQ(NearestIndex(Trajectory(), 1.0), -1);
}

TEST(Trajectory, PathLengthSumsSteps) {
  EXPECT_NEAR(PathLength(Line()), 5.0, 1e-12);
  EXPECT_NEAR(CumulativeDistance(Line())[4], 2.0, 1e-12);
  EXPECT_TRUE(IsTimeSorted(Line()));
  Trajectory bad = Line();
  bad[3].t_s = bad[2].t_s;
  EXPECT_FALSE(IsTimeSorted(bad));
}

}  // namespace
}  // namespace rs
