#include "pipeline/graph/g2o.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "../io/test_util.h"
#include "pipeline/core/error.h"

namespace rs {
namespace {

const std::string kPoseGraphs = RS_SOURCE_DIR "/../shared/datasets/posegraphs-2d/";

TEST(G2o, RoundTripKeepsVerticesEdgesAndFixes) {
  PoseGraph g;
  g.times_s = {0, 1, 2};
  g.world_from_node = {Se2(0, 0, 0), Se2(1.5, -0.25, 0.5), Se2(2, 3, -3.0)};
  GraphEdge e;
  e.i = 0;
  e.j = 1;
  e.i_from_j = Se2(1.5, -0.25, 0.5);
  e.information << 10, 1, 2, 1, 20, 3, 2, 3, 30;
  g.edges.push_back(e);
  GraphEdge d;
  d.type = GraphEdge::Type::kDistance;
  d.i = 2;
  d.j = 0;
  d.distance_m = 3.5;
  d.sigma_m = 0.5;
  g.edges.push_back(d);
  d.form = DistanceForm::kWithin;
  d.distance_m = 1.0;
  g.edges.push_back(d);
  d.form = DistanceForm::kGaussian;
  d.end_i_m = Eigen::Vector2d(0.25, -1.5);  // Anchored ends (lever arms).
  d.end_j_m = Eigen::Vector2d(-0.75, 0.0);
  g.edges.push_back(d);
  g.fixed_nodes = {1};
  const std::string path = TestDir() + "/g.g2o";
  WriteG2o(path, g);
  const PoseGraph r = ReadG2o(path);
  ASSERT_EQ(r.world_from_node.size(), 3u);
  ASSERT_EQ(r.edges.size(), 4u);
  EXPECT_EQ(r.edges[1].end_i_m, Eigen::Vector2d::Zero());
  EXPECT_NEAR((r.edges[3].end_i_m - d.end_i_m).norm(), 0.0, 1e-12);
  EXPECT_NEAR((r.edges[3].end_j_m - d.end_j_m).norm(), 0.0, 1e-12);
  EXPECT_EQ(r.edges[1].form, DistanceForm::kGaussian);
  EXPECT_EQ(r.edges[2].form, DistanceForm::kWithin);
  EXPECT_NEAR(r.edges[2].distance_m, 1.0, 1e-12);
  EXPECT_EQ(r.fixed_nodes, std::vector<int>{1});
  EXPECT_NEAR(r.world_from_node[2].theta(), -3.0, 1e-9);
  EXPECT_NEAR(r.world_from_node[1].y(), -0.25, 1e-12);
  EXPECT_TRUE(r.edges[0].information.isApprox(e.information, 1e-12));
  EXPECT_EQ(r.edges[1].type, GraphEdge::Type::kDistance);
  EXPECT_EQ(r.edges[1].i, 2);
  EXPECT_NEAR(r.edges[1].sigma_m, 0.5, 1e-12);
  EXPECT_NEAR(GraphCost(r), GraphCost(g), 1e-9);
}

TEST(G2o, EdgesOnlyGraphComposesOdometryAndBadLinesAreInputErrors) {
  const std::string dir = TestDir();
  WriteText(dir + "/edges.g2o",
            "# comment\nEDGE_SE2 0 1 1 0 1.5707963267948966 1 0 0 1 0 1\n"
            "EDGE_SE2 2 1 0 -1 0 1 0 0 1 0 1\n");
  const PoseGraph g = ReadG2o(dir + "/edges.g2o");
  ASSERT_EQ(g.world_from_node.size(), 3u);
  EXPECT_NEAR(g.world_from_node[1].x(), 1.0, 1e-12);
  EXPECT_NEAR(g.world_from_node[1].theta(), kPi / 2, 1e-12);
  // 2_from_1 = (0, -1, 0) so 1_from_2 = (0, 1, 0): one metre to the left of pose 1.
  EXPECT_NEAR(g.world_from_node[2].x(), 0.0, 1e-12);
  EXPECT_NEAR(g.world_from_node[2].y(), 0.0, 1e-12);
  EXPECT_EQ(g.fixed_nodes, std::vector<int>{0});
  EXPECT_NEAR(GraphCost(g), 0.0, 1e-20);

  WriteText(dir + "/bad.g2o", "VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 1 1 0 x 1 0 0 1 0 1\n");
  try {
    ReadG2o(dir + "/bad.g2o");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
  }
  // A distance edge has 4 fields, or 8 with the lever arms; 6 is neither, and the message
  // names both forms.
  WriteText(dir + "/distance6.g2o",
            "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2_DISTANCE 0 1 1 1 0.1 0.2\n");
  try {
    ReadG2o(dir + "/distance6.g2o");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("or 8"), std::string::npos) << e.what();
  }
  WriteText(dir + "/unknown.g2o", "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n");
  EXPECT_THROW(ReadG2o(dir + "/unknown.g2o"), InputError);
  EXPECT_THROW(ReadG2o(dir + "/missing.g2o"), InputError);
}

// Costs measured with this solver (1 thread) on 2026-12-13 (given guess) and 2026-12-15
// (default orientation-first guess); the intel.g2o vertices are the dataset's initial guess.
TEST(G2oBenchmark, IntelConverges) {
  const std::string path = kPoseGraphs + "intel.g2o";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "dataset absent: " << path;
  PoseGraph g = ReadG2o(path);
  ASSERT_EQ(g.world_from_node.size(), 1728u);
  ASSERT_EQ(g.edges.size(), 2512u);
  PoseGraph from_given = g;
  SolverOptions given;
  given.initialization = "given";
  const SolveSummary sg = SolvePoseGraph(from_given, given);
  EXPECT_EQ(sg.termination, "CONVERGENCE");
  EXPECT_EQ(sg.initialization, "given");
  EXPECT_NEAR(sg.initial_cost, 275.868, 0.01);
  EXPECT_NEAR(sg.final_cost, 22.502, 0.05);
  const SolveSummary s = SolvePoseGraph(g, SolverOptions{});
  EXPECT_EQ(s.termination, "CONVERGENCE");
  EXPECT_EQ(s.initialization, "orientation_first");
  EXPECT_NEAR(s.initial_cost, 23.716, 0.01);
  EXPECT_NEAR(s.final_cost, 22.502, 0.05);
  EXPECT_NEAR(GraphCost(g), s.final_cost, 1e-6 * s.final_cost);
}

TEST(G2oBenchmark, ManhattanFromComposedOdometry) {
  const std::string path = kPoseGraphs + "manhattan.g2o";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "dataset absent: " << path;
  PoseGraph g = ReadG2o(path);
  ASSERT_EQ(g.world_from_node.size(), 3500u);
  ASSERT_EQ(g.edges.size(), 5453u);
  EXPECT_GT(GraphCost(g), 1e10);  // The composed odometry.
  const SolveSummary s = SolvePoseGraph(g, SolverOptions{});
  EXPECT_EQ(s.termination, "CONVERGENCE");
  EXPECT_EQ(s.initialization, "orientation_first");
  EXPECT_LT(s.initial_cost, 2000.0);
  EXPECT_NEAR(s.final_cost, 1774.52, 1.0);
}

}  // namespace
}  // namespace rs
