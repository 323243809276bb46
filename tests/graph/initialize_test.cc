#include "pipeline/graph/initialize.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "pipeline/graph/g2o.h"
#include "pipeline/graph/pose_graph.h"

namespace rs {
namespace {

const std::string kPoseGraphs = RS_SOURCE_DIR "/../shared/datasets/posegraphs-2d/";

GraphEdge Edge(int i, int j, const std::vector<Se2>& truth, const Eigen::Matrix3d& info) {
  GraphEdge e;
  e.i = i;
  e.j = j;
  e.i_from_j = truth[i].Inverse() * truth[j];
  e.information = info;
  e.family = "test";
  return e;
}

// Three laps of a 10 m square (40 poses a lap, heading winding by 2 pi each lap), odometry
// plus a closure from each pose of laps 2 and 3 to lap 1; exact measurements.
PoseGraph Laps(std::vector<Se2>* truth_out) {
  std::vector<Se2> truth;
  Se2 pose;
  for (int k = 0; k < 120; ++k) {
    truth.push_back(pose);
    pose = pose * Se2(1.0, 0.0, (k % 10 == 9) ? kPi / 2 : 0.0);
  }
  PoseGraph g;
  Eigen::Matrix3d info = Eigen::Matrix3d::Identity();
  info(2, 2) = 100.0;
  info(0, 1) = info(1, 0) = 0.2;
  for (int k = 0; k + 1 < 120; ++k) g.edges.push_back(Edge(k, k + 1, truth, info));
  for (int k = 40; k < 120; ++k) g.edges.push_back(Edge(k % 40, k, truth, info));
  g.times_s.resize(120);
  g.world_from_node.assign(120, Se2(5.0, -3.0, 2.0));  // A useless given estimate.
  g.world_from_node[0] = truth[0];
  *truth_out = truth;
  return g;
}

double MaxError(const std::vector<Se2>& a, const std::vector<Se2>& b) {
  double e = 0.0;
  for (size_t k = 0; k < a.size(); ++k) {
    e = std::max(e, (a[k].translation() - b[k].translation()).norm());
    e = std::max(e, std::abs(NormalizeAngle(a[k].theta() - b[k].theta())));
  }
  return e;
}

TEST(Initialize, ExactMeasurementsGiveTheTruthThroughWindingHeadings) {
  std::vector<Se2> truth;
  const PoseGraph g = Laps(&truth);
  EXPECT_LT(MaxError(SpanningTreeGuess(g), truth), 1e-9);
  EXPECT_LT(MaxError(OrientationFirstGuess(g), truth), 1e-9);
  EXPECT_GT(MaxError(g.world_from_node, truth), 1.0);
}

TEST(Initialize, OrientationFirstAveragesNoisyHeadingsBetterThanTheTree) {
  std::vector<Se2> truth;
  PoseGraph g = Laps(&truth);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (GraphEdge& e : g.edges) {
    e.i_from_j = e.i_from_j * Se2(noise(rng), noise(rng), noise(rng));
  }
  const double tree = MaxError(SpanningTreeGuess(g), truth);
  const double lago = MaxError(OrientationFirstGuess(g), truth);
  EXPECT_LT(lago, 0.5 * tree);  // Measured: tree 2.13, orientation-first 0.66 (seed 7).
  EXPECT_LT(lago, 1.0);
}

TEST(Initialize, NodesWithoutSe2PathKeepTheirEstimate) {
  std::vector<Se2> truth;
  PoseGraph g = Laps(&truth);
  g.world_from_node.push_back(Se2(7, 8, 0.5));
  g.times_s.push_back(0);
  GraphEdge d;
  d.type = GraphEdge::Type::kDistance;
  d.i = 3;
  d.j = 120;
  d.distance_m = 2.0;
  g.edges.push_back(d);
  const std::vector<Se2> guess = OrientationFirstGuess(g);
  EXPECT_EQ(guess[120].x(), 7.0);
  EXPECT_LT(MaxError(std::vector<Se2>(guess.begin(), guess.begin() + 120), truth), 1e-9);
}

TEST(SolvePoseGraph, AutoInitialisationRecoversFromAUselessGuess) {
  std::vector<Se2> truth;
  PoseGraph g = Laps(&truth);
  SolverOptions given;
  given.initialization = "given";
  PoseGraph from_given = g;
  const SolveSummary bad = SolvePoseGraph(from_given, given);
  const SolveSummary s = SolvePoseGraph(g, SolverOptions{});
  EXPECT_EQ(s.initialization, "orientation_first");
  EXPECT_LT(s.final_cost, 1e-12);
  EXPECT_LT(MaxError(g.world_from_node, truth), 1e-6);
  EXPECT_GT(bad.final_cost, 1.0);  // LM alone from the given guess ends in a local minimum.
}

TEST(SolvePoseGraph, AutoInitialisationKeepsTheGivenEstimateOfARadioGraph) {
  std::vector<Se2> truth;
  PoseGraph g = Laps(&truth);
  GraphEdge d;  // A radio closure, which the orientation-first guess would ignore.
  d.type = GraphEdge::Type::kDistance;
  d.i = 0;
  d.j = 60;
  d.distance_m = (truth[0].translation() - truth[60].translation()).norm();
  d.family = "wifi";
  g.edges.push_back(d);
  const std::vector<Se2> start = g.world_from_node;
  SolverOptions o;
  o.max_iterations = 1;
  const SolveSummary s = SolvePoseGraph(g, o);
  EXPECT_EQ(s.initialization, "given");
  PoseGraph tree = g;
  tree.world_from_node = start;
  o.initialization = "orientation_first";  // Asked for explicitly: still taken.
  EXPECT_EQ(SolvePoseGraph(tree, o).initialization, "orientation_first");
}

TEST(SolvePoseGraph, CapFallsBackToDoglegAndWarnsWhenStillUnconverged) {
  std::vector<Se2> truth;
  PoseGraph g = Laps(&truth);
  SolverOptions o;
  o.initialization = "given";
  o.max_iterations = 2;
  o.fallback_iterations = 0;
  PoseGraph a = g;
  const SolveSummary capped = SolvePoseGraph(a, o);
  EXPECT_EQ(capped.termination, "NO_CONVERGENCE");
  EXPECT_EQ(capped.strategy, "levenberg_marquardt");
  ASSERT_EQ(capped.warnings.size(), 1u);
  EXPECT_EQ(capped.warnings[0].find("NO_CONVERGENCE after"), 0u);
  o.fallback_iterations = 3;
  const SolveSummary fallback = SolvePoseGraph(g, o);
  EXPECT_EQ(fallback.strategy, "levenberg_marquardt+dogleg");
  EXPECT_EQ(fallback.iterations, capped.iterations + 4);  // Ceres counts iteration 0.
  EXPECT_LT(fallback.final_cost, capped.final_cost);
  o.initialization = "sideways";
  EXPECT_THROW(SolvePoseGraph(g, o), std::invalid_argument);
}

// The given guess of intel.g2o with every heading turned by up to +-pi and every position moved
// by up to 5 m: the default solver still reaches the cost it reaches from the dataset's own
// guess (within 0.1%); LM from the corrupted guess does not.
TEST(G2oBenchmark, IntelFromCorruptedHeadings) {
  const std::string path = kPoseGraphs + "intel.g2o";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "dataset absent: " << path;
  PoseGraph g = ReadG2o(path);
  PoseGraph reference = g;
  const double best = SolvePoseGraph(reference, SolverOptions{}).final_cost;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> turn(-kPi, kPi), move(-5.0, 5.0);
  for (size_t k = 1; k < g.world_from_node.size(); ++k) {
    const Se2& p = g.world_from_node[k];
    g.world_from_node[k] = Se2(p.x() + move(rng), p.y() + move(rng), p.theta() + turn(rng));
  }
  SolverOptions given;
  given.initialization = "given";
  PoseGraph corrupted = g;
  const SolveSummary lm_only = SolvePoseGraph(corrupted, given);
  const SolveSummary s = SolvePoseGraph(g, SolverOptions{});
  EXPECT_EQ(s.initialization, "orientation_first");
  EXPECT_NEAR(s.final_cost, best, 1e-3 * best);
  EXPECT_GT(lm_only.final_cost, 1.01 * best);
}

TEST(G2o, WritesInputIdsAndTheDistanceTag) {
  PoseGraph g;
  g.times_s = {10, 20};
  g.world_from_node = {Se2(0, 0, 0), Se2(1, 0, 0)};
  GraphEdge d;
  d.type = GraphEdge::Type::kDistance;
  d.i = 0;
  d.j = 1;
  d.distance_m = 1.5;
  d.sigma_m = 0.5;
  g.edges.push_back(d);
  const std::string path = testing::TempDir() + "/ids.g2o";
  WriteG2o(path, g, G2oIds::kTimes, "note one\nnote two");
  const PoseGraph r = ReadG2o(path);
  EXPECT_EQ(r.times_s, (std::vector<double>{10, 20}));
  ASSERT_EQ(r.edges.size(), 1u);
  EXPECT_EQ(r.edges[0].type, GraphEdge::Type::kDistance);
  EXPECT_NEAR(r.edges[0].sigma_m, 0.5, 1e-12);
  EXPECT_EQ(r.fixed_nodes, std::vector<int>{0});
}

}  // namespace
}  // namespace rs
