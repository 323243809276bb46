#include "pipeline/lidar/icp.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "pipeline/lidar/correlative.h"
#include "pipeline/lidar/kdtree2d.h"
#include "pipeline/lidar/scan_prep.h"
#include "tests/lidar/synthetic_scans.h"

namespace rs {
namespace {

std::vector<Eigen::Vector2d> Prepared(const ScanPoints& s) {
  ScanPrepOptions prep;
  return PrepareScan(s, prep).p_in_robot;
}

TEST(KdTree2dTest, NearestMatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5, 5);
  std::vector<Eigen::Vector2d> pts(500);
  for (auto& p : pts) p = Eigen::Vector2d(u(rng), u(rng));
  const KdTree2d tree(pts);
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector2d x(u(rng), u(rng));
    int brute = 0;
    for (int i = 1; i < 500; ++i) {
      if ((pts[i] - x).squaredNorm() < (pts[brute] - x).squaredNorm()) brute = i;
    }
    double d_sq = 0;
    EXPECT_EQ(tree.Nearest(x, 1e9, &d_sq), brute);
    EXPECT_NEAR(d_sq, (pts[brute] - x).squaredNorm(), 1e-12);
    std::vector<int> knn;
    tree.KNearest(x, 5, 1e9, &knn);
    ASSERT_EQ(knn.size(), 5u);
    EXPECT_EQ(knn[0], brute);
    for (size_t k = 1; k < knn.size(); ++k) {
      EXPECT_LE((pts[knn[k - 1]] - x).squaredNorm(), (pts[knn[k]] - x).squaredNorm());
    }
  }
  EXPECT_EQ(tree.Nearest(Eigen::Vector2d(100, 100), 1.0, nullptr), -1);
}

TEST(IcpTest, RecoversKnownTransformFromIdentityGuess) {
  std::mt19937 rng(42);
  const auto walls = test::Room();
  const Se2 world_from_a(4.0, 2.5, 0.3);
  const Se2 a_from_b(0.3, -0.1, 5.0 * kPi / 180.0);
  const Se2 mount(0.1, 0.0, 0.0);
  const auto scan_a = test::CastScan(walls, world_from_a, mount, 0.01, &rng);
  const auto scan_b = test::CastScan(walls, world_from_a * a_from_b, mount, 0.01, &rng);
  const IcpResult r = MatchScans(Prepared(scan_a), Prepared(scan_b), Se2(), IcpOptions());
  const Se2 err = Between(a_from_b, r.target_from_source);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(err.translation().norm(), 0.01);
  EXPECT_LT(std::abs(err.theta()), 0.2 * kPi / 180.0);
  EXPECT_LT(r.fitness_m2, 0.005);  // Point-to-point, 0.1 m voxels.
  EXPECT_GT(r.num_matched, 0.9 * r.num_source);
  // Covariance and information are exactly symmetric (an aliased in-place symmetrization
  // left them asymmetric in the last bit) and inverse to each other.
  EXPECT_EQ(r.covariance, r.covariance.transpose());
  EXPECT_EQ(r.information, r.information.transpose());
  EXPECT_LT((r.covariance * r.information - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  // Covariance and information: symmetric positive definite, covariance above the floors.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> cov(r.covariance), info(r.information);
  EXPECT_GT(cov.eigenvalues().minCoeff(), 0.0);
  EXPECT_GT(info.eigenvalues().minCoeff(), 0.0);
  EXPECT_GE(r.covariance(0, 0), 0.02 * 0.02 * 0.99);
  EXPECT_GE(r.covariance(2, 2), 0.005 * 0.005 * 0.99);
  EXPECT_NEAR((r.covariance * r.information - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-6);
}

TEST(IcpTest, RejectsMatchAgainstAnotherPlace) {
  std::mt19937 rng(3);
  const auto walls = test::Room();
  const auto scan_a = test::CastScan(walls, Se2(2.0, 2.5, 0.0), Se2(), 0.01, &rng);
  // A long corridor 1.6 m wide: a different place.
  const std::vector<Segment> corridor = {{Eigen::Vector2d(-20, -0.8), Eigen::Vector2d(20, -0.8)},
                                         {Eigen::Vector2d(-20, 0.8), Eigen::Vector2d(20, 0.8)}};
  const auto scan_b = test::CastScan(corridor, Se2(), Se2(), 0.01, &rng);
  const auto a = Prepared(scan_a), b = Prepared(scan_b);
  const IcpResult r = MatchScans(a, b, Se2(), IcpOptions());
  const double avg = 0.5 * (a.size() + b.size());
  // The paper's rule (fitness < 0.1 m^2 and matched > half the average count) fails.
  EXPECT_FALSE(r.fitness_m2 < 0.1 && r.num_matched > 0.5 * avg)
      << "fitness " << r.fitness_m2 << " matched " << r.num_matched << " of " << avg;
}

TEST(IcpTest, FitnessCountsUnmatchedPointsWithinItsRange) {
  // Target: a 4 m wall. Source: the same wall (80 points), 20 points on a wall 0.8 m behind
  // it (beyond the 0.3 m matched distance, within the 1 m fitness range) and 10 points 3 m
  // away. At the true pose: fitness = 20 * 0.64 / 100 = 0.128 m^2 (the 3 m points are out of
  // range), which fails the paper's fitness < 0.1; a score over the matched points only would
  // be 0. With fitness_range_m = 0 (PCL's default, every point): (12.8 + 10 * 9) / 110.
  std::vector<Eigen::Vector2d> target, source;
  for (int k = 0; k < 80; ++k) target.emplace_back(0.05 * k, 1.0);
  source = target;
  for (int k = 0; k < 20; ++k) source.emplace_back(0.2 * k, 1.8);
  for (int k = 0; k < 10; ++k) source.emplace_back(0.4 * k, 4.0);
  IcpOptions options;
  const IcpTarget t(target, options);
  int matched = 0;
  EXPECT_NEAR(t.Fitness(source, Se2(), 0.3, &matched), 0.128, 1e-9);
  EXPECT_EQ(matched, 80);
  IcpResult r;
  r.fitness_m2 = 0.128;
  r.num_matched = matched;
  EXPECT_FALSE(AcceptMatch(r, target.size(), source.size(), 0.1, 0.5));
  r.fitness_m2 = t.Fitness(target, Se2(), 0.3, &r.num_matched);
  EXPECT_NEAR(r.fitness_m2, 0.0, 1e-12);
  EXPECT_TRUE(AcceptMatch(r, target.size(), target.size(), 0.1, 0.5));
  options.fitness_range_m = 0.0;
  EXPECT_NEAR(IcpTarget(target, options).Fitness(source, Se2(), 0.3, &matched), 102.8 / 110, 1e-9);
  EXPECT_EQ(matched, 80);
}

TEST(CorrelativeTest, FindsPoseMetresFromGuess) {
  std::mt19937 rng(11);
  const auto walls = test::Room();
  const Se2 world_from_a(2.5, 3.0, 0.0);
  const Se2 a_from_b(1.0, 0.5, 0.4);
  const auto a = Prepared(test::CastScan(walls, world_from_a, Se2(), 0.01, &rng));
  const auto b = Prepared(test::CastScan(walls, world_from_a * a_from_b, Se2(), 0.01, &rng));
  // Guess 2.2 m and 0.3 rad off.
  const Se2 guess = a_from_b * Se2(-1.5, 1.6, -0.3);
  const IcpResult plain = MatchScans(a, b, guess, IcpOptions());
  const auto seeds = CorrelativeSearch(a, b, guess, CorrelativeOptions());
  ASSERT_FALSE(seeds.empty());
  const IcpResult refined = MatchScans(a, b, seeds.front().target_from_source, IcpOptions());
  const Se2 err = Between(a_from_b, refined.target_from_source);
  EXPECT_LT(err.translation().norm(), 0.02);
  EXPECT_LT(std::abs(err.theta()), 0.01);
  EXPECT_GT(seeds.front().score, 0.5);
  // Without the coarse search ICP alone does not get there.
  EXPECT_GT(Between(a_from_b, plain.target_from_source).translation().norm(), 0.1);
}

}  // namespace
}  // namespace rs
