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
  EXPECT_TRUE(InterpolateAt(t, 5.0).has_value());  // The plain lookup bridges the gap ...
  EXPECT_FALSE(InterpolateInSession(t, 5.0, starts).has_value());  // ... this one does not.
  EXPECT_TRUE(BetweenSessions(t, starts, 4.5));
  EXPECT_FALSE(BetweenSessions(t, starts, 4.0));  // A pose of session 0 ...
  EXPECT_FALSE(BetweenSessions(t, starts, 6.0));  // ... and session 1's first pose.
  EXPECT_FALSE(BetweenSessions(t, starts, 3.5));
  EXPECT_FALSE(BetweenSessions(t, {}, 4.5));
  EXPECT_NEAR(InterpolateInSession(t, 6.5, starts)->x(), 3.25, 1e-12);
  EXPECT_NEAR(InterpolateInSession(t, 6.0, starts)->x(), 3.0, 1e-12);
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
