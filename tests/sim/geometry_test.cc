#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "pipeline/sim/geometry.h"
#include "pipeline/sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace rs {
namespace {

double BruteForceRay(const std::vector<Wall>& walls, const Eigen::Vector2d& o,
                     const Eigen::Vector2d& d, double max_m) {
  double best = std::numeric_limits<double>::infinity();
  for (const Wall& w : walls) {
    const double t = sim::RaySegmentHit(o, d, w.segment);
    if (t >= 0.0 && t < best) best = t;
  }
  return best <= max_m ? best : std::numeric_limits<double>::infinity();
}

TEST(GeometryTest, GridRayCastMatchesBruteForce) {
  const World world = LoadWorld(WorldPath("building"));
  const sim::WallGrid grid(world.walls, 1.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0.5, 95.5), uy(0.5, 59.5), ua(-kPi, kPi);
  int finite = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector2d o(ux(rng), uy(rng));
    const double a = ua(rng);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    const double expected = BruteForceRay(world.walls, o, d, 20.0);
    const double got = grid.CastRay(o, d, 20.0);
    if (std::isfinite(expected)) {
      ++finite;
      ASSERT_NEAR(got, expected, 1e-9) << "ray " << i;
    } else {
      ASSERT_FALSE(std::isfinite(got)) << "ray " << i;
    }
  }
  EXPECT_GT(finite, 2500);
}

TEST(GeometryTest, CrossingLossCountsEachWallOnce) {
  std::vector<Wall> walls;
  for (int k = 0; k < 5; ++k) walls.push_back({{{2.0 + 3 * k, -5}, {2.0 + 3 * k, 5}}, 1.5 + k});
  const sim::WallGrid grid(walls, 1.0);
  int n = 0;
  // Crosses all five walls: 1.5 + 2.5 + 3.5 + 4.5 + 5.5 = 17.5 dB.
  EXPECT_NEAR(grid.CrossingLoss({0, 0.3}, {20, -0.2}, &n), 17.5, 1e-12);
  EXPECT_EQ(n, 5);
  EXPECT_NEAR(grid.CrossingLoss({0, 0}, {6, 0}, &n), 4.0, 1e-12);
  EXPECT_EQ(n, 2);
  // Endpoints far outside the grid (LTE cells) are clipped, not lost.
  EXPECT_NEAR(grid.CrossingLoss({-800, 0.1}, {3, 0}, &n), 1.5, 1e-12);
  EXPECT_EQ(n, 1);
  EXPECT_NEAR(grid.CrossingLoss({0, 6}, {20, 6}, &n), 0.0, 1e-12);
  EXPECT_EQ(n, 0);
}

TEST(GeometryTest, GridRayCastIsBitIdenticalToTestingEveryWall) {
  const World world = LoadWorld(WorldPath("building"));
  const sim::WallGrid grid(world.walls, 1.0);
  std::mt19937_64 rng(11);
  // Origins inside and outside the floor plan, ranges up to 150 m (past the grid box).
  std::uniform_real_distribution<double> ux(-20.0, 116.0), uy(-20.0, 80.0), ua(-kPi, kPi);
  int hits = 0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector2d o(ux(rng), uy(rng));
    const double a = ua(rng), range_m = 1.0 + 149.0 * (i % 7) / 6.0;
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    const double expected = grid.BruteForceCastRay(o, d, range_m);
    const double got = grid.CastRay(o, d, range_m);
    hits += std::isfinite(expected);
    if (std::isfinite(expected)) {
      ASSERT_EQ(got, expected) << "ray " << i;
    } else {
      ASSERT_FALSE(std::isfinite(got)) << "ray " << i;
    }
  }
  EXPECT_GT(hits, 2400);
}

TEST(GeometryTest, GridCrossingLossMatchesTestingEveryWall) {
  const World world = LoadWorld(WorldPath("building"));
  const sim::WallGrid grid(world.walls, 1.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-30.0, 126.0), uy(-30.0, 90.0);
  int crossed = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector2d a(ux(rng), uy(rng)), b(ux(rng), uy(rng));
    int n_grid = -1, n_brute = -2;
    const double got = grid.CrossingLoss(a, b, &n_grid);
    const double expected = grid.BruteForceCrossingLoss(a, b, &n_brute);
    ASSERT_EQ(n_grid, n_brute) << "segment " << i;
    // The building's attenuations are whole dB: sums in any order are exact.
    ASSERT_EQ(got, expected) << "segment " << i;
    crossed += n_grid > 0;
  }
  EXPECT_GT(crossed, 2100);
}

TEST(GeometryTest, CappedLossStopsEarlyWithTheSameAnswer) {
  const World world = LoadWorld(WorldPath("building"));
  const sim::WallGrid grid(world.walls, 1.0);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> ux(-5.0, 101.0), uy(-5.0, 65.0);
  int capped = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d a(ux(rng), uy(rng)), b(ux(rng), uy(rng));
    for (double scale : {1.0, 0.5, 0.0}) {
      for (double cap_db : {30.0, 20.0, 7.5}) {
        const double expected = std::min(cap_db, scale * grid.CrossingLoss(a, b, nullptr));
        ASSERT_EQ(grid.CappedLoss(a, b, scale, cap_db), expected) << i;
        capped += expected == cap_db;
      }
    }
  }
  EXPECT_GT(capped, 3000);  // Many paths reach the cap, where the traversal stops early.
  // A negative attenuation makes partial sums non-monotone: no early stop, exact sum.
  std::vector<Wall> walls;
  for (int k = 0; k < 4; ++k) walls.push_back({{{1.0 + k, -1}, {1.0 + k, 1}}, k < 3 ? 5.0 : -8.0});
  const sim::WallGrid odd(walls, 1.0);
  EXPECT_EQ(odd.CappedLoss({0, 0}, {10, 0}, 1.0, 10.0), 7.0);
}

TEST(GeometryTest, LossReachesIsTheCrossingLossAgainstTheLevel) {
  const World world = LoadWorld(WorldPath("building"));
  const sim::WallGrid grid(world.walls, 1.0);
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> ux(-5.0, 101.0), uy(-5.0, 65.0), level(-2.0, 40.0);
  int reached = 0, not_reached = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector2d a(ux(rng), uy(rng)), b(ux(rng), uy(rng));
    const double scale = i % 3 == 0 ? 0.5 : 1.0, level_db = level(rng);
    // Whole-dB attenuations: the sum is exact in any order.
    const bool expected = scale * grid.BruteForceCrossingLoss(a, b, nullptr) >= level_db;
    ASSERT_EQ(grid.LossReaches(a, b, scale, level_db), expected) << i;
    (expected ? reached : not_reached) += 1;
  }
  EXPECT_GT(reached, 600);
  EXPECT_GT(not_reached, 600);
  // Unprovable: a negative scale or attenuation (the sum need not grow along the path).
  EXPECT_FALSE(grid.LossReaches({0, 0}, {90, 50}, -1.0, -100.0));
  const sim::WallGrid odd({{{{1, -1}, {1, 1}}, 5.0}, {{{2, -1}, {2, 1}}, -1.0}}, 1.0);
  EXPECT_FALSE(odd.LossReaches({0, 0}, {10, 0}, 1.0, 1.0));
  EXPECT_TRUE(
      sim::WallGrid({{{{1, -1}, {1, 1}}, 5.0}}, 1.0).LossReaches({0, 0}, {10, 0}, 1.0, 5.0));
}

TEST(GeometryTest, SegmentDistances) {
  const Segment a{{0, 0}, {10, 0}}, b{{5, 2}, {5, 8}}, c{{5, -1}, {5, 1}};
  EXPECT_NEAR(sim::SegmentDistance(a, b), 2.0, 1e-12);
  EXPECT_NEAR(sim::SegmentDistance(a, c), 0.0, 1e-12);
  EXPECT_NEAR(sim::PointSegmentDistance({13, 4}, a), 5.0, 1e-12);
}

}  // namespace
}  // namespace rs
