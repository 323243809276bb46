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
