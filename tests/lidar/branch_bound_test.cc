// Branch-and-bound global search (pipeline/lidar/branch_bound.h) on ray-cast scans.
#include "pipeline/lidar/branch_bound.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "pipeline/lidar/icp.h"
#include "pipeline/lidar/scan_prep.h"
#include "tests/lidar/synthetic_scans.h"

namespace rs {
namespace {

std::vector<Eigen::Vector2d> Prepared(const ScanPoints& s) {
  return PrepareScan(s, ScanPrepOptions()).p_in_robot;
}

struct RoomPair {
  Se2 a_from_b{1.5, 0.8, 2.5};
  std::vector<Eigen::Vector2d> a, b;
  RoomPair() {
    std::mt19937 rng(5);
    const auto walls = test::Room();
    const Se2 world_from_a(2.5, 3.0, 0.0);
    a = Prepared(test::CastScan(walls, world_from_a, Se2(), 0.01, &rng));
    b = Prepared(test::CastScan(walls, world_from_a * a_from_b, Se2(), 0.01, &rng));
  }
};

TEST(BranchBoundTest, FindsPoseMetresAndRadiansFromGuess) {
  const RoomPair r;
  BranchBoundOptions o;
  o.linear_window_m = 5.0;
  o.angular_window_rad = kPi;
  o.min_score = 0.0;
  // Guess 3.4 m and 2.5 rad off: no local method gets there.
  const Se2 guess(-1.0, 3.2, 0.0);
  const auto m = BranchBoundSubmap(r.a, o).Match(r.b, guess);
  ASSERT_TRUE(m.has_value());
  std::printf("bnb: score %.3f nodes %d pose %.3f %.3f %.3f\n", m->score, m->nodes,
              m->target_from_source.x(), m->target_from_source.y(), m->target_from_source.theta());
  const Se2 coarse = Between(r.a_from_b, m->target_from_source);
  EXPECT_LT(coarse.translation().norm(), 0.15);
  EXPECT_LT(std::abs(coarse.theta()), 2.0 * o.angular_step_rad);
  EXPECT_GT(m->score, 0.45);
  const IcpResult fine = MatchScans(r.a, r.b, m->target_from_source, IcpOptions());
  const Se2 err = Between(r.a_from_b, fine.target_from_source);
  EXPECT_LT(err.translation().norm(), 0.02);
  EXPECT_LT(std::abs(err.theta()), 0.01);
  const IcpResult plain = MatchScans(r.a, r.b, guess, IcpOptions());
  EXPECT_GT(Between(r.a_from_b, plain.target_from_source).translation().norm(), 0.5);
}

TEST(BranchBoundTest, PruningKeepsTheExhaustiveOptimum) {
  const RoomPair r;
  BranchBoundOptions o;
  o.linear_window_m = 2.0;
  o.angular_window_rad = 0.3;
  o.min_score = 0.0;
  const Se2 guess = r.a_from_b * Se2(0.7, -0.9, 0.2);
  BranchBoundOptions exhaustive = o;
  exhaustive.depth = 0;  // Every pose of the window scored at the finest step.
  const auto pruned = BranchBoundSubmap(r.a, o).Match(r.b, guess);
  const auto full = BranchBoundSubmap(r.a, exhaustive).Match(r.b, guess);
  ASSERT_TRUE(pruned && full);
  EXPECT_NEAR(pruned->score, full->score, 1e-9);
  EXPECT_LT(Between(full->target_from_source, pruned->target_from_source).translation().norm(),
            1e-9);
  // The bounds pruned most of the window.
  EXPECT_LT(pruned->nodes * 10, full->nodes);
}

TEST(BranchBoundTest, MinScoreRejectsAnotherPlace) {
  std::mt19937 rng(7);
  const auto room = Prepared(test::CastScan(test::Room(), Se2(2.5, 3.0, 0.0), Se2(), 0.01, &rng));
  const auto ring =
      Prepared(test::CastScan(test::RingCorridor(), Se2(8.0, 1.0, 0.0), Se2(), 0.01, &rng));
  BranchBoundOptions o;
  o.linear_window_m = 5.0;
  EXPECT_FALSE(BranchBoundSubmap(room, o).Match(ring, Se2()).has_value());
  o.min_score = 0.0;  // The same search without the threshold returns its best pose.
  const auto best = BranchBoundSubmap(room, o).Match(ring, Se2());
  ASSERT_TRUE(best.has_value());
  std::printf("other place: best score %.3f\n", best->score);
  EXPECT_LT(best->score, BranchBoundOptions().min_score);
}

}  // namespace
}  // namespace rs
