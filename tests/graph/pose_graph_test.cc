#include "pipeline/graph/pose_graph.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rs {
namespace {

TEST(DistanceResidual, FiniteAndZeroJacobianAtCoincidentPoses) {
  const Se2 a(1.0, 2.0, 0.3), b(1.0, 2.0, -1.2);
  Eigen::Vector3d ji, jj;
  const double r = DistanceResidual(a, b, 2.0, 0.5, 1e-3, &ji, &jj);
  EXPECT_NEAR(r, (1e-3 - 2.0) / 0.5, 1e-12);
  EXPECT_TRUE(ji.allFinite());
  EXPECT_TRUE(jj.allFinite());
  EXPECT_EQ(ji.norm(), 0.0);
  EXPECT_EQ(jj.norm(), 0.0);
}

TEST(DistanceResidual, ValueAndJacobianMatchFiniteDifferences) {
  const Se2 a(1.0, 2.0, 0.3), b(4.0, -2.0, 2.0);
  Eigen::Vector3d ji, jj;
  const double r = DistanceResidual(a, b, 4.0, 0.5, 1e-3, &ji, &jj);
  EXPECT_NEAR(r, (std::sqrt(25.0 + 1e-6) - 4.0) / 0.5, 1e-12);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[k] = h;
    const Se2 a2(a.x() + d[0], a.y() + d[1], a.theta() + d[2]);
    const Se2 b2(b.x() + d[0], b.y() + d[1], b.theta() + d[2]);
    EXPECT_NEAR((DistanceResidual(a2, b, 4.0, 0.5, 1e-3) - r) / h, ji[k], 1e-5);
    EXPECT_NEAR((DistanceResidual(a, b2, 4.0, 0.5, 1e-3) - r) / h, jj[k], 1e-5);
  }
  EXPECT_NEAR(ji[0], -3.0 / 5.0 / 0.5, 1e-6);  // d r / d x_i = -(x_j - x_i) / (|d| sigma).
  EXPECT_EQ(ji[2], 0.0);
}

TEST(DistanceEdgeResidual, WithinIsZeroInsideTheBoundAndGrowsBeyond) {
  GraphEdge e;
  e.type = GraphEdge::Type::kDistance;
  e.distance_m = 4.0;
  e.sigma_m = 0.5;
  e.form = DistanceForm::kWithin;
  Eigen::Vector3d ji, jj;
  // 3 m apart, bound 4 m: no cost, no gradient.
  EXPECT_EQ(DistanceEdgeResidual(Se2(1, 2, 0.3), Se2(4, 2, -1), e, 1e-3, &ji, &jj), 0.0);
  EXPECT_EQ(ji.norm(), 0.0);
  EXPECT_EQ(jj.norm(), 0.0);
  // 5 m apart (3-4-5): r = (5 - 4) / 0.5, gradient along the separation, 1 / sigma per metre.
  const Se2 a(1, 2, 0.3), b(4, 6, -1);
  const double r = DistanceEdgeResidual(a, b, e, 1e-3, &ji, &jj);
  EXPECT_NEAR(r, 2.0, 1e-6);
  EXPECT_NEAR(jj.x(), 0.6 / 0.5, 1e-6);
  EXPECT_NEAR(jj.y(), 0.8 / 0.5, 1e-6);
  EXPECT_EQ(jj.z(), 0.0);
  EXPECT_NEAR((ji + jj).norm(), 0.0, 1e-12);
  const double h = 1e-6;
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    step[k] = h;
    const Se2 b2(b.x() + step.x(), b.y() + step.y(), b.theta());
    EXPECT_NEAR((DistanceEdgeResidual(a, b2, e, 1e-3) - r) / h, jj[k], 1e-5);
  }
  // Further out it grows linearly; the Gaussian form of the same edge is the paper's.
  EXPECT_NEAR(DistanceEdgeResidual(a, Se2(7, 10, 0), e, 1e-3), 12.0, 1e-6);
  e.form = DistanceForm::kGaussian;
  EXPECT_NEAR(DistanceEdgeResidual(Se2(1, 2, 0.3), Se2(4, 2, -1), e, 1e-3),
              DistanceResidual(Se2(1, 2, 0.3), Se2(4, 2, -1), 4.0, 0.5, 1e-3), 1e-15);
  EXPECT_NEAR(DistanceEdgeResidual(Se2(1, 2, 0.3), Se2(4, 2, -1), e, 1e-3), -2.0, 1e-6);
}

TEST(DistanceEdgeResidual, LeverArmsMoveTheEndsWithTheNodeFrames) {
  GraphEdge e;
  e.type = GraphEdge::Type::kDistance;
  e.distance_m = 2.0;
  e.sigma_m = 0.5;
  e.end_i_m = Eigen::Vector2d(1.0, 0.0);   // 1 m ahead of node i
  e.end_j_m = Eigen::Vector2d(0.0, -2.0);  // 2 m to the right of node j
  const Se2 a(0.0, 0.0, kPi / 2), b(4.0, 3.0, 0.0);
  // Ends (0, 1) and (4, 1): 4 m apart.
  const auto [p_i, p_j] = DistanceEnds(a, b, e);
  EXPECT_NEAR((p_i - Eigen::Vector2d(0.0, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((p_j - Eigen::Vector2d(4.0, 1.0)).norm(), 0.0, 1e-12);
  Eigen::Vector3d ji, jj;
  const double r = DistanceEdgeResidual(a, b, e, 1e-3, &ji, &jj);
  EXPECT_NEAR(r, (std::sqrt(16.0 + 1e-6) - 2.0) / 0.5, 1e-12);
  // Turning node i moves its end across the separation: d r / d theta_i = -(ds/dtheta).u / sigma
  // with ds/dtheta = (-1, 0) for the end at (0, 1), u = (1, 0): +2.
  EXPECT_NEAR(ji[2], 2.0, 1e-6);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[k] = h;
    const Se2 a2(a.x() + d[0], a.y() + d[1], a.theta() + d[2]);
    const Se2 b2(b.x() + d[0], b.y() + d[1], b.theta() + d[2]);
    EXPECT_NEAR((DistanceEdgeResidual(a2, b, e, 1e-3) - r) / h, ji[k], 1e-5);
    EXPECT_NEAR((DistanceEdgeResidual(a, b2, e, 1e-3) - r) / h, jj[k], 1e-5);
  }
  // The solver's cost agrees with the residual.
  PoseGraph g;
  g.times_s = {0, 1};
  g.world_from_node = {a, b};
  e.i = 0;
  e.j = 1;
  g.edges = {e};
  EXPECT_NEAR(GraphCost(g), 0.5 * r * r, 1e-9);
}

// Two poses a long way apart along the path: odometry (sigma 2 m over that travel) says they
// are `odometry_m` apart; a radio closure at high similarity has mean 6 m, sigma 3.5 m and a
// 0.9 quantile of 10 m (the ILC floor's shape: pairs mostly much closer than the mean).
PoseGraph ClosureGraph(double odometry_m, DistanceForm form) {
  PoseGraph g;
  g.times_s = {0, 1};
  g.world_from_node = {Se2(0, 0, 0), Se2(odometry_m, 0, 0)};
  GraphEdge o;
  o.i = 0;
  o.j = 1;
  o.i_from_j = Se2(odometry_m, 0, 0);
  o.information = Eigen::Vector3d(0.25, 0.25, 100).asDiagonal();
  o.family = "odometry";
  GraphEdge d;
  d.type = GraphEdge::Type::kDistance;
  d.i = 0;
  d.j = 1;
  d.form = form;
  d.distance_m = form == DistanceForm::kWithin ? 10.0 : 6.0;
  d.sigma_m = 3.5;
  d.family = "wifi";
  g.edges = {o, d};
  return g;
}

TEST(SolvePoseGraph, GaussianClosurePushesClosePosesApartWithinDoesNot) {
  SolverOptions options;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  PoseGraph gaussian = ClosureGraph(1.0, DistanceForm::kGaussian);
  PoseGraph within = ClosureGraph(1.0, DistanceForm::kWithin);
  SolvePoseGraph(gaussian, options);
  SolvePoseGraph(within, options);
  // Gaussian: the information-weighted mean of 1 m (variance 4) and 6 m (variance 12.25).
  const double expected = (1.0 / 4.0 + 6.0 / 12.25) / (1.0 / 4.0 + 1.0 / 12.25);
  EXPECT_NEAR(gaussian.world_from_node[1].x(), expected, 1e-3);
  EXPECT_GT(gaussian.world_from_node[1].x(), 2.2);  // Pushed more than a metre apart.
  EXPECT_NEAR(within.world_from_node[1].x(), 1.0, 1e-6);
  // Beyond the bound, the within closure pulls: odometry 20 m, bound 10 m.
  PoseGraph far = ClosureGraph(20.0, DistanceForm::kWithin);
  const SolveSummary s = SolvePoseGraph(far, options);
  const double pulled = 10.0 + 10.0 * 12.25 / (12.25 + 4.0);  // Weighted between 10 and 20.
  EXPECT_NEAR(far.world_from_node[1].x(), pulled, 1e-3);
  ASSERT_EQ(s.families.size(), 2u);
  EXPECT_NEAR(s.families[1].rms_distance_error_m, pulled - 10.0, 1e-3);
}

TEST(Se2Residual, ZeroAtMeasurementAndWhitenedByInformation) {
  const Se2 a(1.0, 2.0, 3.0), i_from_j(0.5, -0.2, 0.4);
  const Se2 b = a * i_from_j;
  EXPECT_LT(Se2Residual(a, b, i_from_j, Eigen::Matrix3d::Identity()).norm(), 1e-12);
  // Perturb the heading of b by 0.1 rad: the angle residual is 0.1 * sqrt(info_theta), also
  // across the +-pi wrap (a.theta + 0.4 = 3.4 rad wraps).
  const Se2 b2(b.translation(), b.theta() + 0.1);
  const Eigen::Vector3d r =
      Se2Residual(a, b2, i_from_j, Eigen::Vector3d(1.0, 1.0, 4.0).asDiagonal());
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
  EXPECT_NEAR(r[2], 0.2, 1e-12);
  // Translation error is expressed in the measured frame j (g2o): shift b by 1 m along
  // world x while b's heading is 3.4 rad.
  const Se2 b3(b.x() + 1.0, b.y(), b.theta());
  const Eigen::Vector3d r3 = Se2Residual(a, b3, i_from_j, Eigen::Matrix3d::Identity());
  EXPECT_NEAR(r3[0], std::cos(b.theta()), 1e-12);
  EXPECT_NEAR(r3[1], -std::sin(b.theta()), 1e-12);
}

TEST(ParseLossSpec, AcceptsAndRejects) {
  LossSpec s;
  ASSERT_TRUE(ParseLossSpec("wifi:cauchy:2.5", &s));
  EXPECT_EQ(s.family, "wifi");
  EXPECT_EQ(s.type, "cauchy");
  EXPECT_EQ(s.scale, 2.5);
  ASSERT_TRUE(ParseLossSpec("odometry:none", &s));
  EXPECT_EQ(s.type, "none");
  EXPECT_FALSE(ParseLossSpec("wifi:huber", &s));  // Needs a scale.
  EXPECT_FALSE(ParseLossSpec("wifi:tukey:1", &s));
  EXPECT_FALSE(ParseLossSpec("wifi:huber:-1", &s));
  EXPECT_FALSE(ParseLossSpec(":none", &s));
}

// Three poses in a row, odometry says 1 m steps, a distance edge claims 0 to 2 is 3 m: the
// solution is the weighted compromise, and the first pose is untouched.
PoseGraph LineGraph(double sigma_odometry_m, double sigma_distance_m) {
  PoseGraph g;
  g.times_s = {0, 1, 2};
  g.world_from_node = {Se2(0, 0, 0), Se2(1, 0, 0), Se2(2, 0, 0)};
  for (int k = 0; k < 2; ++k) {
    GraphEdge e;
    e.i = k;
    e.j = k + 1;
    e.i_from_j = Se2(1, 0, 0);
    e.information = Eigen::Vector3d(1, 1, 1e4).asDiagonal();
    e.information.topLeftCorner<2, 2>() /= sigma_odometry_m * sigma_odometry_m;
    e.family = "odometry";
    g.edges.push_back(e);
  }
  GraphEdge d;
  d.type = GraphEdge::Type::kDistance;
  d.i = 0;
  d.j = 2;
  d.distance_m = 3.0;
  d.sigma_m = sigma_distance_m;
  d.family = "wifi";
  g.edges.push_back(d);
  return g;
}

TEST(SolvePoseGraph, WeightedCompromiseAndFixedFirstPose) {
  PoseGraph g = LineGraph(0.1, 0.1);
  SolverOptions options;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  const SolveSummary s = SolvePoseGraph(g, options);
  EXPECT_TRUE(s.usable);
  EXPECT_LT(s.final_cost, s.initial_cost);
  // Two odometry steps (variance 0.01 each) against one distance (variance 0.01):
  // x2 = 2 + (3 - 2) * 0.02 / 0.03.
  EXPECT_NEAR(g.world_from_node[2].x(), 2.0 + 2.0 / 3.0, 1e-4);
  EXPECT_NEAR(g.world_from_node[1].x(), 1.0 + 1.0 / 3.0, 1e-4);
  EXPECT_EQ(g.world_from_node[0].x(), 0.0);
  EXPECT_EQ(g.world_from_node[0].y(), 0.0);
  EXPECT_EQ(g.world_from_node[0].theta(), 0.0);
  ASSERT_EQ(s.families.size(), 2u);
  EXPECT_EQ(s.families[0].family, "odometry");
  EXPECT_EQ(s.families[1].family, "wifi");
  EXPECT_NEAR(s.families[1].rms_distance_error_m, 1.0 / 3.0, 1e-4);
  EXPECT_NEAR(s.families[1].initial_cost, 0.5 * 100.0, 1e-3);
}

TEST(SolvePoseGraph, CauchyLossDownweightsAnOutlier) {
  PoseGraph plain = LineGraph(0.1, 0.01), robust = LineGraph(0.1, 0.01);
  SolverOptions options;
  SolvePoseGraph(plain, options);
  options.losses = {{"odometry", "none", 1.0}, {"*", "cauchy", 1.0}};
  const SolveSummary s = SolvePoseGraph(robust, options);
  EXPECT_NEAR(plain.world_from_node[2].x(), 3.0, 0.05);  // The 1 cm distance edge wins.
  EXPECT_LT(robust.world_from_node[2].x(), 2.1);         // The 100-sigma outlier is ignored.
  EXPECT_TRUE(s.usable);
}

TEST(SolvePoseGraph, ChainPreconditionedCgReachesTheCholeskyMinimum) {
  // Three laps of a 12 m square at 1 m steps with biased odometry, SE2 closures and distance
  // closures between the laps: CGNR preconditioned by the odometry chain's factor
  // (linear_solver "cgnr_chain") ends at the sparse Cholesky minimum.
  std::vector<Se2> truth;
  for (int lap = 0; lap < 3; ++lap) {
    for (int k = 0; k < 48; ++k) {
      const int side = k / 12, s = k % 12;
      const double x[4] = {1.0 * s, 12.0, 12.0 - s, 0.0}, y[4] = {0.0, 1.0 * s, 12.0, 12.0 - s};
      truth.emplace_back(x[side], y[side], side * kPi / 2);
    }
  }
  PoseGraph g;
  Se2 odo = truth[0];
  for (size_t k = 0; k < truth.size(); ++k) {
    g.times_s.push_back(k);
    if (k > 0) {
      const Se2 step = Between(truth[k - 1], truth[k]);
      GraphEdge e;
      e.i = static_cast<int>(k) - 1;
      e.j = static_cast<int>(k);
      e.family = "odometry";
      e.i_from_j = Se2(step.x() * 1.02, step.y(), step.theta() + 0.01);
      e.information = Eigen::Vector3d(100.0, 100.0, 400.0).asDiagonal();
      odo = odo * e.i_from_j;
      g.edges.push_back(e);
    }
    g.world_from_node.push_back(odo);
  }
  for (int k = 48; k < 144; k += 3) {
    GraphEdge loop;
    loop.i = k - 48;
    loop.j = k;
    loop.family = "icp";
    loop.i_from_j = Between(truth[k - 48], truth[k]);
    loop.information = Eigen::Vector3d(25.0, 25.0, 100.0).asDiagonal();
    g.edges.push_back(loop);
    GraphEdge d;
    d.type = GraphEdge::Type::kDistance;
    d.i = k - 47;
    d.j = k;
    d.distance_m = 1.0;
    d.sigma_m = 0.5;
    d.family = "wifi";
    g.edges.push_back(d);
  }
  PoseGraph cholesky = g, cg = g;
  SolverOptions options;
  options.initialization = "given";
  const SolveSummary a = SolvePoseGraph(cholesky, options);
  options.linear_solver = "cgnr_chain";
  const SolveSummary b = SolvePoseGraph(cg, options);
  ASSERT_TRUE(a.usable && b.usable);
  EXPECT_LT(a.final_cost, 0.01 * a.initial_cost);
  EXPECT_NEAR(b.final_cost, a.final_cost, 1e-4 * a.final_cost);
  for (size_t k = 0; k < g.world_from_node.size(); ++k) {
    EXPECT_NEAR(cg.world_from_node[k].x(), cholesky.world_from_node[k].x(), 1e-2) << k;
    EXPECT_NEAR(cg.world_from_node[k].y(), cholesky.world_from_node[k].y(), 1e-2) << k;
  }
  options.linear_solver = "dense_qr";
  EXPECT_THROW(SolvePoseGraph(cg, options), std::invalid_argument);
}

TEST(SolvePoseGraph, RejectsBadEdges) {
  PoseGraph g = LineGraph(0.1, 0.1);
  g.edges[0].j = 7;
  EXPECT_THROW(SolvePoseGraph(g, SolverOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace rs
