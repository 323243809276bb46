#include "pipeline/radio/consistency.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rs::radio {
namespace {

// Odometry: two laps of a 40 m x 20 m rectangle at 1 m/s, one pose per second.
Trajectory TwoLapOdometry() {
  Trajectory t;
  double time = 0.0;
  for (int lap = 0; lap < 2; ++lap) {
    for (int x = 0; x < 40; ++x) t.push_back({time++, Se2(x, 0, 0)});
    for (int y = 0; y < 20; ++y) t.push_back({time++, Se2(40, y, kPi / 2)});
    for (int x = 40; x > 0; --x) t.push_back({time++, Se2(x, 20, kPi)});
    for (int y = 20; y > 0; --y) t.push_back({time++, Se2(0, y, -kPi / 2)});
  }
  return t;
}

Constraint Closure(double ti, double tj, double d = 0.5, double sigma = 1.0) {
  Constraint c;
  c.type = Constraint::Type::kDistance;
  c.t_i_s = ti;
  c.t_j_s = tj;
  c.distance_m = d;
  c.sigma_m = sigma;
  c.source = "wifi";
  return c;
}

ConsistencyOptions Sequence() {
  ConsistencyOptions o;
  o.method = "sequence";
  return o;
}

TEST(Consistency, RunsOfRevisitsKeptIsolatedClosuresDropped) {
  const Trajectory odo = TwoLapOdometry();  // Lap length 120 s.
  std::vector<Constraint> closures;
  for (int k = 10; k < 30; k += 2) closures.push_back(Closure(k, k + 120.0));  // A true run.
  closures.push_back(Closure(50, 150));   // Alone: (40, 10) vs (30, 0) in truth.
  closures.push_back(Closure(100, 200));  // Alone.
  ConsistencyStats stats;
  const std::vector<int> support = CountSupport(closures, odo, Sequence(), &stats);
  EXPECT_GE(support[0], 2);  // Run neighbours within 10 m: up to 5 on each side.
  EXPECT_EQ(support[10], 0);
  EXPECT_EQ(support[11], 0);
  const auto kept = FilterConsistent(closures, odo, Sequence(), &stats);
  EXPECT_EQ(kept.size(), 10u);
  EXPECT_EQ(stats.num_rejected, 2);
  EXPECT_EQ(stats.num_input, 12);
  for (const Constraint& c : kept) EXPECT_LT(c.t_i_s, 30.0);
}

TEST(Consistency, RunCutShortByThePathEndIsNotJudged) {
  const Trajectory odo = TwoLapOdometry();  // 240 m of path, one pose per metre.
  std::vector<Constraint> closures;
  // The route's last fingerprint (235 m, 5 m from the path's end) matches three first-lap
  // places: every pair shares that fingerprint, so none supports another.
  for (double t : {113.0, 115.0, 117.0}) closures.push_back(Closure(t, 235.0));
  closures.push_back(Closure(60, 200));  // Alone, far from both ends: judged, rejected.
  const std::vector<int> support = CountSupport(closures, odo, Sequence(), nullptr);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(support[k], kNotJudged) << k;
  EXPECT_EQ(support[3], 0);
  ConsistencyStats stats;
  const auto kept = FilterConsistent(closures, odo, Sequence(), &stats);
  EXPECT_EQ(kept.size(), 3u);
  EXPECT_EQ(stats.num_rejected, 1);
}

TEST(Consistency, PairwiseTriangleTestRejectsIncompatibleNeighbours) {
  const Trajectory odo = TwoLapOdometry();
  // Both claim ~0.5 m; their first ends are 8 m apart along pass 1 but their second ends 1 m
  // apart along pass 2: | |a| - |b| | = 7 m > 0.5 + 0.5 + 2 sqrt(0.5) + 0.05 * 9 = 2.9 m.
  std::vector<Constraint> pair = {Closure(10, 130, 0.5, 0.5), Closure(18, 131, 0.5, 0.5)};
  EXPECT_EQ(CountSupport(pair, odo, Sequence(), nullptr), (std::vector<int>{0, 0}));
  // Compatible when both move 8 m.
  pair[1] = Closure(18, 138, 0.5, 0.5);
  EXPECT_EQ(CountSupport(pair, odo, Sequence(), nullptr), (std::vector<int>{1, 1}));
  // A looser tolerance (large sigma) accepts the first pair again.
  pair[1] = Closure(18, 131, 0.5, 5.0);
  EXPECT_EQ(CountSupport(pair, odo, Sequence(), nullptr), (std::vector<int>{1, 1}));
}

TEST(Consistency, SharedFingerprintIsNoSupportAndNoneKeepsAll) {
  const Trajectory odo = TwoLapOdometry();
  std::vector<Constraint> c = {Closure(10, 130), Closure(10, 132), Closure(10, 134)};
  EXPECT_EQ(CountSupport(c, odo, Sequence(), nullptr), (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(FilterConsistent(c, odo, ConsistencyOptions{}, nullptr).size(), 3u);
  // Outside the odometry: kept, counted -1.
  c.push_back(Closure(10, 1000));
  EXPECT_EQ(CountSupport(c, odo, Sequence(), nullptr).back(), -1);
  EXPECT_EQ(FilterConsistent(c, odo, Sequence(), nullptr).size(), 1u);
}

TEST(Consistency, SessionStartsAndEndsExemptAndNoSupportAcrossAGap) {
  const Trajectory odo = TwoLapOdometry();       // One pose per metre; travel s = t.
  const std::vector<double> sessions = {125.0};  // Session 0: s 0-124, session 1: s 125-239.
  // 118 lies 6 m before session 0's end, 130 lies 5 m after session 1's start, 200 in neither.
  const std::vector<Constraint> alone = {Closure(60, 118), Closure(60, 130), Closure(60, 200)};
  EXPECT_EQ(CountSupport(alone, odo, Sequence(), nullptr), (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(CountSupport(alone, odo, Sequence(), nullptr, sessions),
            (std::vector<int>{kNotJudged, kNotJudged, 0}));
  EXPECT_EQ(FilterConsistent(alone, odo, Sequence(), nullptr, sessions).size(), 2u);
  // Neighbours along both passes, but the second ends lie on either side of the gap: the
  // odometry displacement between them is not measured, so neither supports the other.
  ConsistencyOptions one = Sequence();
  one.min_support = 1;
  const std::vector<Constraint> across = {Closure(20, 121), Closure(23, 127)};
  EXPECT_EQ(CountSupport(across, odo, one, nullptr), (std::vector<int>{1, 1}));
  EXPECT_EQ(CountSupport(across, odo, one, nullptr, sessions),
            (std::vector<int>{kNotJudged, kNotJudged}));
  // Nor does one merge cell (120-130 m along the second pass) span the gap.
  MergeOptions merge;
  merge.cell_m = 10.0;
  EXPECT_EQ(MergeClosures(across, odo, merge, nullptr).size(), 1u);
  EXPECT_EQ(MergeClosures(across, odo, merge, nullptr, sessions).size(), 2u);
}

TEST(ConsistencyOptions, CheckRejectsBadValues) {
  ConsistencyOptions o;
  o.method = "pcm";
  EXPECT_THROW(o.Check(), OptionError);
  o = Sequence();
  o.min_support = 0;
  EXPECT_THROW(o.Check(), OptionError);
  o = Sequence();
  o.window_m = 0.0;
  EXPECT_THROW(o.Check(), OptionError);
  EXPECT_NO_THROW(Sequence().Check());
}

Constraint WithSimilarity(Constraint c, double s) {
  c.attributes = {{"similarity", s}};
  return c;
}

TEST(MergeClosures, SameStretchesBecomeOneClosureWithCombinedInformation) {
  const Trajectory odo = TwoLapOdometry();  // 1 m of travel per s; lap 120 m.
  MergeOptions o;
  o.cell_m = 10.0;
  std::vector<Constraint> c = {
      WithSimilarity(Closure(11, 131, 2.0, 2.0), 0.80),  // cell (1, 13)
      WithSimilarity(Closure(13, 135, 4.0, 1.0), 0.90),  // cell (1, 13): the representative
      WithSimilarity(Closure(15, 125, 1.0, 1.0), 0.95),  // cell (1, 12): alone
      WithSimilarity(Closure(19, 139, 3.0, 2.0), 0.70),  // cell (1, 13)
      WithSimilarity(Closure(10, 1000), 0.99),           // outside the odometry: unchanged
  };
  c.push_back(c[0]);
  c.back().source = "lte";  // Another technology is never merged with WiFi.
  MergeStats stats;
  const std::vector<Constraint> m = MergeClosures(c, odo, o, &stats);
  EXPECT_EQ(stats.num_input, 6);
  EXPECT_EQ(stats.num_output, 4);
  ASSERT_EQ(m.size(), 4u);
  // Information 1/4 + 1 + 1/4 = 1.5; z = (2/4 + 4 + 3/4) / 1.5 = 3.5 m.
  EXPECT_DOUBLE_EQ(m[0].t_i_s, 13.0);
  EXPECT_DOUBLE_EQ(m[0].t_j_s, 135.0);
  EXPECT_NEAR(m[0].distance_m, 3.5, 1e-12);
  EXPECT_NEAR(m[0].sigma_m, 1.0 / std::sqrt(1.5), 1e-12);
  EXPECT_EQ(m[0].attributes.back().first, "merged_count");
  EXPECT_DOUBLE_EQ(m[0].attributes.back().second, 3.0);
  EXPECT_DOUBLE_EQ(m[1].t_i_s, 15.0);
  EXPECT_DOUBLE_EQ(m[1].sigma_m, 1.0);
  EXPECT_DOUBLE_EQ(m[2].t_j_s, 1000.0);
  EXPECT_EQ(m[3].source, "lte");
  // cell_m 0: the input as it is.
  EXPECT_EQ(MergeClosures(c, odo, MergeOptions{}, &stats).size(), 6u);
  EXPECT_EQ(stats.num_output, 6);
  o.cell_m = -1.0;
  EXPECT_THROW(o.Check(), OptionError);
}

}  // namespace
}  // namespace rs::radio
