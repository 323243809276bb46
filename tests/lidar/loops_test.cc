#include "pipeline/lidar/lidar_loops.h"

#include <gtest/gtest.h>

#include "tests/lidar/synthetic_scans.h"

namespace rs {
namespace {

TEST(LoopRuleTest, FitnessAndMatchedThresholdsOfThePaper) {
  const LidarLoopsOptions o;
  auto accept = [&](double fitness_m2, int matched, size_t n_i, size_t n_j) {
    IcpResult r;
    r.fitness_m2 = fitness_m2;
    r.num_matched = matched;
    return AcceptMatch(r, n_i, n_j, o.max_fitness_m2, o.min_matched_ratio);
  };
  EXPECT_TRUE(accept(0.099, 301, 600, 600));
  EXPECT_FALSE(accept(0.1, 301, 600, 600));   // fitness must be < 0.1
  EXPECT_FALSE(accept(0.05, 300, 600, 600));  // matched must be > half of 600
  EXPECT_TRUE(accept(0.05, 251, 400, 600));   // average of 400 and 600 is 500
  EXPECT_FALSE(accept(0.05, 250, 400, 600));
}

// A straight out-and-back route along x: keyframe k at route distance k (m). Odometry is
// exact; the robot passes the same place going out (i) and coming back (j).
struct Revisit {
  std::vector<Se2> odom;
  std::vector<double> route_m;
  Revisit() {
    for (int k = 0; k <= 40; ++k) {
      const double x = k <= 20 ? k : 40 - k;
      odom.emplace_back(x, 0.0, k <= 20 ? 0.0 : kPi);
      route_m.push_back(k);
    }
  }
  LoopClosure Closure(int i, int j, const Se2& error = Se2()) const {
    LoopClosure l;
    l.i = i;
    l.j = j;
    l.i_from_j = Between(odom[i], odom[j]) * error;
    l.passes_rule = true;
    return l;
  }
};

TEST(LoopConsistencyTest, RejectsWrongAndLoneClosures) {
  const Revisit r;
  const LidarLoopsOptions o;
  std::vector<LoopClosure> c = {r.Closure(5, 35), r.Closure(6, 34), r.Closure(7, 33),
                                r.Closure(8, 32, Se2(1.5, 0.0, 0.0)),    // wrong by 1.5 m
                                r.Closure(18, 22, Se2(0.8, 0.4, 0.2))};  // wrong and alone
  CheckLoopConsistency(r.odom, r.route_m, o, &c);
  EXPECT_TRUE(c[0].accepted);
  EXPECT_TRUE(c[1].accepted);
  EXPECT_TRUE(c[2].accepted);
  EXPECT_EQ(c[0].consistent, 2);
  EXPECT_EQ(c[0].inconsistent, 0);  // Counts among the survivors.
  EXPECT_FALSE(c[3].accepted);
  EXPECT_EQ(c[3].consistent, 0);
  EXPECT_FALSE(c[4].accepted);
  EXPECT_EQ(c[4].consistent + c[4].inconsistent, 0);

  // A lone wrong closure cannot pass, even when it passed the paper's rule.
  std::vector<LoopClosure> lone = {r.Closure(10, 30, Se2(0.0, 1.0, 0.0))};
  CheckLoopConsistency(r.odom, r.route_m, o, &lone);
  EXPECT_FALSE(lone[0].accepted);
  // Two wrong closures of one scan (same i, neighbouring j) agree with each other but are
  // not independent: both rejected.
  std::vector<LoopClosure> twins = {r.Closure(10, 30, Se2(0.0, 5.0, 0.0)),
                                    r.Closure(10, 31, Se2(0.0, 5.0, 0.0))};
  CheckLoopConsistency(r.odom, r.route_m, o, &twins);
  EXPECT_FALSE(twins[0].accepted);
  EXPECT_FALSE(twins[1].accepted);
  // Aliasing: two wrong closures shifted alike (a corridor with regular doors) agree with each
  // other; the three correct ones agree with each other. Greedy consensus keeps the latter.
  std::vector<LoopClosure> aliased = {r.Closure(5, 35), r.Closure(7, 33), r.Closure(9, 31),
                                      r.Closure(6, 34, Se2(3.5, 0.0, 0.0)),
                                      r.Closure(8, 32, Se2(3.5, 0.0, 0.0))};
  CheckLoopConsistency(r.odom, r.route_m, o, &aliased);
  EXPECT_TRUE(aliased[0].accepted && aliased[1].accepted && aliased[2].accepted);
  EXPECT_FALSE(aliased[3].accepted);
  EXPECT_FALSE(aliased[4].accepted);
  // With the check off, it would.
  LidarLoopsOptions off = o;
  off.min_consistent_neighbours = 0;
  CheckLoopConsistency(r.odom, r.route_m, off, &lone);
  EXPECT_TRUE(lone[0].accepted);
}

TEST(LoopCandidatesTest, NearOnRadioFarAlongRoute) {
  const Revisit r;
  std::vector<std::optional<Se2>> radio(r.odom.begin(), r.odom.end());
  radio[3].reset();
  LidarLoopsOptions o;
  o.max_candidate_distance_m = 1.5;
  o.min_route_separation_m = 10.0;
  o.window_growth_per_m = 0.0;
  const auto cand = FindLoopCandidates(radio, r.route_m, o);
  // Every j >= 21 finds its mirror i = 40 - j when far enough along the route.
  for (const auto& [i, j] : cand) {
    EXPECT_LT(i, j);
    EXPECT_GE(r.route_m[j] - r.route_m[i], 10.0);
    EXPECT_LE((radio[i]->translation() - radio[j]->translation()).norm(), 1.5);
    EXPECT_NE(i, 3);
  }
  ASSERT_FALSE(cand.empty());
  EXPECT_EQ(cand.back(), std::make_pair(0, 40));
  EXPECT_EQ(cand.size(), 16u);  // j = 25..40
  for (const auto& [i, j] : cand) {
    if (j == 37) {
      EXPECT_EQ(i, 2);  // Mirror i = 3 has no radio pose: nearest of 2 and 4.
    }
  }
}

TEST(LoopCandidatesTest, WindowGrowsWithRouteSeparation) {
  // A drifting seed (dead reckoning, no radio): the way back is 3 m off to the side.
  const Revisit r;
  std::vector<std::optional<Se2>> seed;
  for (size_t k = 0; k < r.odom.size(); ++k) {
    seed.emplace_back(r.odom[k] * Se2(0.0, k > 20 ? -3.0 : 0.0, 0.0));
  }
  LidarLoopsOptions o;
  o.max_candidate_distance_m = 1.5;
  o.min_route_separation_m = 10.0;
  o.window_growth_per_m = 0.0;
  EXPECT_TRUE(FindLoopCandidates(seed, r.route_m, o).empty());  // Fixed window: none.
  o.window_growth_per_m = 0.1;
  o.max_window_growth_m = 2.0;
  EXPECT_DOUBLE_EQ(WindowGrowth(10.0, o), 1.0);
  EXPECT_DOUBLE_EQ(WindowGrowth(40.0, o), 2.0);  // Capped.
  const auto cand = FindLoopCandidates(seed, r.route_m, o);
  ASSERT_FALSE(cand.empty());
  for (const auto& [i, j] : cand) {
    // 3 m apart on the seed needs a growth >= 1.5 m: route separation >= 15 m.
    EXPECT_GE(r.route_m[j] - r.route_m[i], 15.0);
  }
}

TEST(MatchLoopTest, RecoversClosureFromRadioGuessMetresOff) {
  std::mt19937 rng(5);
  const auto walls = test::Room();
  ScanPrepOptions prep;
  const Se2 world_from_i(2.0, 2.0, 0.2), world_from_j(2.6, 2.4, 0.8);
  const auto a = PrepareScan(test::CastScan(walls, world_from_i, Se2(), 0.01, &rng), prep);
  const auto b = PrepareScan(test::CastScan(walls, world_from_j, Se2(), 0.01, &rng), prep);
  const Se2 truth = Between(world_from_i, world_from_j);
  const Se2 guess = truth * Se2(1.8, -1.2, 0.25);
  const LoopClosure l = MatchLoop(a.p_in_robot, b.p_in_robot, guess, LidarLoopsOptions());
  EXPECT_TRUE(l.passes_rule) << "fitness " << l.icp.fitness_m2 << " matched " << l.icp.num_matched
                             << " of " << l.avg_points;
  const Se2 err = Between(truth, l.i_from_j);
  EXPECT_LT(err.translation().norm(), 0.03);
  EXPECT_LT(std::abs(err.theta()), 0.01);
  EXPECT_GT(l.guess_correction_m, 1.5);
  // Coming back the other way (2.9 rad) the closure passes too; the same scan left 0.4 m
  // off the found pose fails the paper's fitness < 0.1 (points between the 0.3 m matched
  // distance and the 1 m fitness range count).
  const Se2 world_from_back(2.6, 2.4, 2.9);
  const auto c = PrepareScan(test::CastScan(walls, world_from_back, Se2(), 0.01, &rng), prep);
  const Se2 truth_back = Between(world_from_i, world_from_back);
  const LoopClosure back =
      MatchLoop(a.p_in_robot, c.p_in_robot, truth_back * Se2(1.8, -1.2, 0.25), LidarLoopsOptions());
  EXPECT_LT(Between(truth_back, back.i_from_j).translation().norm(), 0.05);
  EXPECT_TRUE(back.passes_rule);
  int matched = 0;
  const double off_m2 =
      IcpTarget(a.p_in_robot, IcpOptions())
          .Fitness(c.p_in_robot, back.i_from_j * Se2(0.4, 0.0, 0.0), 0.3, &matched);
  EXPECT_GT(off_m2, 0.1);
}

TEST(MatchLoopTest, CorridorMatchIsDegenerate) {
  std::mt19937 rng(6);
  const std::vector<Segment> corridor = {{Eigen::Vector2d(-30, -1), Eigen::Vector2d(30, -1)},
                                         {Eigen::Vector2d(-30, 1), Eigen::Vector2d(30, 1)}};
  ScanPrepOptions prep;
  const auto a = PrepareScan(test::CastScan(corridor, Se2(0, 0, 0), Se2(), 0.01, &rng), prep);
  const auto b = PrepareScan(test::CastScan(corridor, Se2(2, 0.2, 0.1), Se2(), 0.01, &rng), prep);
  const LoopClosure l = MatchLoop(a.p_in_robot, b.p_in_robot, Se2(1, 0, 0), LidarLoopsOptions());
  EXPECT_TRUE(l.passes_rule);        // The walls fit ...
  EXPECT_FALSE(l.well_constrained);  // ... but not where along the corridor.
  EXPECT_GT(l.max_translation_sigma_m, 0.1);
}

}  // namespace
}  // namespace rs
