#include "pipeline/graph/session_placement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pipeline/graph/graph_builder.h"

namespace rs {
namespace {

// A seeded random walk in a 40 m x 30 m hall, cut into `num_sessions` sessions; each session's
// nodes are given in its own frame session_from_world (a random unknown offset; with
// `rotate` also a random heading).
struct Scene {
  std::vector<Eigen::Vector2d> p_in_world;
  std::vector<PlacementNode> nodes;
  std::vector<Se2> world_from_session;  // Truth.
};

Scene MakeScene(int num_sessions, int nodes_per_session, bool rotate, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  for (int k = 0; k < num_sessions; ++k) {
    const double theta = rotate ? (u(rng) * 2.0 - 1.0) * kPi : 0.0;
    const Se2 world_from_session(u(rng) * 200.0 - 100.0, u(rng) * 200.0 - 100.0, theta);
    s.world_from_session.push_back(world_from_session);
    Eigen::Vector2d p(u(rng) * 40.0, u(rng) * 30.0);
    double heading = u(rng) * 2.0 * kPi;
    for (int n = 0; n < nodes_per_session; ++n) {
      heading += (u(rng) - 0.5) * 0.8;
      Eigen::Vector2d next = p + Eigen::Vector2d(std::cos(heading), std::sin(heading));
      if (next.x() < 0 || next.x() > 40 || next.y() < 0 || next.y() > 30) {
        heading += kPi;
        next = p;
      }
      p = next;
      s.p_in_world.push_back(p);
      const Eigen::Vector2d local = world_from_session.Inverse() * p;
      s.nodes.push_back({k, Se2(local.x(), local.y(), heading - theta)});
    }
  }
  return s;
}

// True closures: node pairs of different sessions closer than 3 m, every 7th one, with the
// model of a radio closure (mean 2 m, sigma 1 m); plus `num_false` random far pairs.
std::vector<PlacementClosure> Closures(const Scene& s, int num_false, unsigned seed) {
  std::vector<PlacementClosure> out;
  int count = 0;
  for (size_t i = 0; i < s.nodes.size(); ++i) {
    for (size_t j = i + 1; j < s.nodes.size(); ++j) {
      if (s.nodes[i].session == s.nodes[j].session) continue;
      if ((s.p_in_world[i] - s.p_in_world[j]).norm() > 3.0) continue;
      if (count++ % 7 == 0) {
        out.push_back({static_cast<int>(i), static_cast<int>(j), 2.0, 1.0, 0.95});
      }
    }
  }
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(s.nodes.size()) - 1);
  while (num_false > 0) {
    const int i = pick(rng), j = pick(rng);
    if (s.nodes[i].session == s.nodes[j].session) continue;
    if ((s.p_in_world[i] - s.p_in_world[j]).norm() < 15.0) continue;
    out.push_back({i, j, 2.0, 1.0, 0.99});  // False closures look even more similar.
    --num_false;
  }
  return out;
}

// Largest error of the recovered offsets relative to the root session (translation m, rad).
void OffsetErrors(const Scene& s, const SessionPlacement& p, double* max_m, double* max_rad) {
  int root = 0;
  while (p.parent[root] >= 0 || !p.placed[root]) ++root;
  *max_m = 0.0;
  *max_rad = 0.0;
  for (size_t k = 0; k < s.world_from_session.size(); ++k) {
    if (!p.placed[k]) continue;
    const Se2 truth = s.world_from_session[root].Inverse() * s.world_from_session[k];
    const Se2 est = p.world_from_session[root].Inverse() * p.world_from_session[k];
    *max_m = std::max(*max_m, (truth.translation() - est.translation()).norm());
    *max_rad = std::max(*max_rad, std::abs(NormalizeAngle(truth.theta() - est.theta())));
  }
}

TEST(PlaceSessions, RecoversUnknownSe2Offsets) {
  const Scene s = MakeScene(5, 400, true, 11);
  const std::vector<PlacementClosure> closures = Closures(s, 0, 1);
  SessionPlacementOptions options;
  const SessionPlacement p = PlaceSessions(5, s.nodes, closures, options);
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(p.placed[k]) << "session " << k;
  double max_m, max_rad;
  OffsetErrors(s, p, &max_m, &max_rad);
  RecordProperty("max_offset_error_m", std::to_string(max_m));
  EXPECT_LT(max_m, 1.0);
  EXPECT_LT(max_rad, 0.05);
}

// Closure ends given as lever arms on other nodes of their session (the anchored layout of
// pose_graph.h): placement registers the measured points, not the nodes they hang on.
TEST(PlaceSessions, RegistersTheMeasuredPointsOfAnchoredEnds) {
  const Scene s = MakeScene(5, 400, true, 11);
  const auto moved = [&](int k) {  // a node 8 poses away in the same session, and the lever
    const int a = k % 400 < 392 ? k + 8 : k - 8;  // 400 nodes per session
    return std::make_pair(a, Eigen::Vector2d(s.nodes[a].session_from_node.Inverse() *
                                             s.nodes[k].session_from_node.translation()));
  };
  std::vector<PlacementClosure> anchored, bare;
  for (PlacementClosure c : Closures(s, 0, 1)) {
    const auto [i, end_i] = moved(c.i);
    const auto [j, end_j] = moved(c.j);
    c.i = i;
    c.j = j;
    bare.push_back(c);
    c.end_i_m = end_i;
    c.end_j_m = end_j;
    anchored.push_back(c);
  }
  double anchored_m, bare_m, rad;
  OffsetErrors(s, PlaceSessions(5, s.nodes, anchored, SessionPlacementOptions()), &anchored_m,
               &rad);
  EXPECT_LT(anchored_m, 1.0);
  EXPECT_LT(rad, 0.05);
  const SessionPlacement p = PlaceSessions(5, s.nodes, bare, SessionPlacementOptions());
  OffsetErrors(s, p, &bare_m, &rad);
  EXPECT_GT(bare_m, 2.0 * anchored_m);  // the levers matter here
}

// The placed frame is the first session's odometry frame, whichever session the merges
// started from (a merged campaign's world frame, as a single session's).
TEST(PlaceSessions, TheFirstSessionDefinesTheWorldFrame) {
  Scene s = MakeScene(5, 400, true, 11);
  // Session 0 the smallest (150 nodes), so the merges start from another session.
  s.nodes.erase(s.nodes.begin() + 150, s.nodes.begin() + 400);
  s.p_in_world.erase(s.p_in_world.begin() + 150, s.p_in_world.begin() + 400);
  const SessionPlacement p =
      PlaceSessions(5, s.nodes, Closures(s, 0, 1), SessionPlacementOptions());
  ASSERT_TRUE(p.placed[0]);
  double max_m, max_rad;
  OffsetErrors(s, p, &max_m, &max_rad);
  EXPECT_LT(max_m, 1.0);
  EXPECT_NEAR(p.world_from_session[0].x(), 0.0, 1e-9);
  EXPECT_NEAR(p.world_from_session[0].y(), 0.0, 1e-9);
  EXPECT_NEAR(p.world_from_session[0].theta(), 0.0, 1e-9);
}

TEST(PlaceSessions, RobustToInjectedFalseClosures) {
  const Scene s = MakeScene(5, 400, true, 12);
  std::vector<PlacementClosure> closures = Closures(s, 0, 2);
  const size_t num_true = closures.size();
  closures = Closures(s, static_cast<int>(num_true), 3);  // As many false ones as true ones.
  SessionPlacementOptions options;
  const SessionPlacement p = PlaceSessions(5, s.nodes, closures, options);
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(p.placed[k]) << "session " << k;
  double max_m, max_rad;
  OffsetErrors(s, p, &max_m, &max_rad);
  EXPECT_LT(max_m, 1.5);
  EXPECT_LT(max_rad, 0.05);
  int false_inliers = 0;
  for (size_t k = num_true; k < closures.size(); ++k) false_inliers += p.inlier[k];
  EXPECT_LT(false_inliers, 0.05 * num_true);
  // Without the robust registration (every closure an inlier) the same data place badly:
  // the test can fail.
  SessionPlacementOptions loose = options;
  loose.inlier_sigma = 1e3;
  const SessionPlacement bad = PlaceSessions(5, s.nodes, closures, loose);
  OffsetErrors(s, bad, &max_m, &max_rad);
  EXPECT_GT(max_m, 3.0);
}

TEST(PlaceSessions, TranslationModelAndAnUntiedSession) {
  Scene s = MakeScene(4, 300, false, 13);
  std::vector<PlacementClosure> closures;
  for (const PlacementClosure& c : Closures(s, 0, 4)) {
    // Session 3 loses every closure: nothing ties it.
    if (s.nodes[c.i].session != 3 && s.nodes[c.j].session != 3) closures.push_back(c);
  }
  SessionPlacementOptions options;
  options.model = "translation";
  const SessionPlacement p = PlaceSessions(4, s.nodes, closures, options);
  EXPECT_TRUE(p.placed[0] && p.placed[1] && p.placed[2]);
  EXPECT_FALSE(p.placed[3]);
  EXPECT_EQ(p.num_components, 2);
  EXPECT_EQ(p.component[3], 1);
  // Kept at its odometry guess.
  EXPECT_EQ(p.world_from_session[3].x(), 0.0);
  EXPECT_EQ(p.world_from_session[3].theta(), 0.0);
  double max_m, max_rad;
  OffsetErrors(s, p, &max_m, &max_rad);
  EXPECT_LT(max_m, 1.0);
  EXPECT_EQ(max_rad, 0.0);
}

TEST(PlaceSessions, TooFewInliersLeaveASessionUnplaced) {
  const Scene s = MakeScene(2, 300, true, 14);
  std::vector<PlacementClosure> closures = Closures(s, 0, 5);
  ASSERT_GE(closures.size(), 6u);
  closures = {closures.front(), closures[closures.size() / 2], closures.back()};
  SessionPlacementOptions options;  // min_inliers 4
  const SessionPlacement p = PlaceSessions(2, s.nodes, closures, options);
  EXPECT_EQ(p.num_components, 2);
  EXPECT_EQ(p.placed[0] + p.placed[1], 1);
  options.min_inliers = 2;
  options.min_baseline_sigma = 0.0;
  const SessionPlacement q = PlaceSessions(2, s.nodes, closures, options);
  EXPECT_EQ(q.num_components, 1);
}

// A tie between nodes i and j of the scene: their true relative pose.
PlacementTie TrueTie(const Scene& s, int i, int j) {
  const auto world = [&](int k) {
    return s.world_from_session[s.nodes[k].session] * s.nodes[k].session_from_node;
  };
  return {i, j, Between(world(i), world(j)), Eigen::Vector3d(400.0, 400.0, 1000.0).asDiagonal()};
}

// Real closures' distances have a long tail beyond mean + sigma (the ILC floor's, the split
// held-out world's): here every closure is a true match, three fifths of them within 1.2 noise
// scales and two fifths 2.4 or 2.8 scales apart (each node of session 1 matched twice, in opposite
// directions, so the fit on all of them is exact). The default inlier_sigma (3) keeps all of
// them and recovers the offset exactly; at 2 the 12 far ones are outliers.
TEST(PlaceSessions, DefaultThresholdKeepsTheLongTailOfTrueClosures) {
  const Se2 world_from_b(30.0, -10.0, 0.3);
  const double mean_m = 6.0, sigma_m = 3.5, scale_m = std::hypot(mean_m, sigma_m);
  const double whitened[5] = {0.3, 0.8, 1.2, 2.4, 2.8};
  std::vector<PlacementNode> nodes;
  std::vector<PlacementClosure> closures;
  for (int k = 0; k < 15; ++k) {
    const Eigen::Vector2d p_b(12.0 * k, 25.0 * (k % 3));  // World frame; spread out.
    const double dir = 0.7 * k;
    const Eigen::Vector2d d =
        whitened[k % 5] * scale_m * Eigen::Vector2d(std::cos(dir), std::sin(dir));
    const int b = static_cast<int>(nodes.size());
    nodes.push_back({1, Se2(world_from_b.Inverse() * p_b, 0.0)});
    for (const Eigen::Vector2d& p_a : {Eigen::Vector2d(p_b + d), Eigen::Vector2d(p_b - d)}) {
      closures.push_back({static_cast<int>(nodes.size()), b, mean_m, sigma_m, 0.9});
      nodes.push_back({0, Se2(p_a, 0.0)});
    }
  }
  SessionPlacementOptions options;
  EXPECT_EQ(options.inlier_sigma, 3.0);
  const SessionPlacement p = PlaceSessions(2, nodes, closures, options);
  ASSERT_TRUE(p.placed[1]);
  EXPECT_EQ(p.num_inliers[1], 30);
  const Se2 est = p.world_from_session[0].Inverse() * p.world_from_session[1];
  EXPECT_LT((est.translation() - world_from_b.translation()).norm(), 1e-6);
  EXPECT_LT(std::abs(NormalizeAngle(est.theta() - world_from_b.theta())), 1e-8);
  options.inlier_sigma = 2.0;
  const SessionPlacement tight = PlaceSessions(2, nodes, closures, options);
  EXPECT_EQ(tight.num_inliers[1], 18);  // Only the 18 within 1.2 scales.
}

// SE2 ties between sessions (LiDAR loop closures) place them without any radio closure; a
// false tie among true ones is outvoted.
TEST(PlaceSessions, SessionsTiedBySe2ConstraintsArePlacedByThem) {
  const Scene s = MakeScene(3, 200, true, 21);
  std::vector<PlacementTie> ties = {TrueTie(s, 10, 250), TrueTie(s, 420, 300),
                                    TrueTie(s, 150, 399)};
  PlacementTie wrong = TrueTie(s, 60, 210);
  wrong.i_from_j = Se2(20.0, -5.0, 1.0) * wrong.i_from_j;
  ties.push_back(wrong);
  const SessionPlacementOptions options;
  const SessionPlacement without = PlaceSessions(3, s.nodes, {}, options);
  EXPECT_EQ(without.num_components, 3);  // Radio closures only: nothing ties the sessions.
  const SessionPlacement p = PlaceSessions(3, s.nodes, {}, options, ties);
  EXPECT_EQ(p.num_components, 1);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(p.placed[k]) << "session " << k;
  double max_m, max_rad;
  OffsetErrors(s, p, &max_m, &max_rad);
  EXPECT_LT(max_m, 1e-6);
  EXPECT_LT(max_rad, 1e-9);
  EXPECT_EQ(p.num_ties, (std::vector<int>{3, 4, 1}));
  PlacementTie out_of_range;
  out_of_range.j = 900;
  EXPECT_THROW(PlaceSessions(3, s.nodes, {}, options, {out_of_range}), std::invalid_argument);
}

// In a built graph, an SE2 edge between sessions (optimize_lidar's LiDAR loops) places them.
TEST(PlaceGraphSessions, UsesSe2EdgesBetweenSessions) {
  const Scene s = MakeScene(2, 100, true, 22);
  PoseGraph g;
  for (size_t k = 0; k < s.nodes.size(); ++k) {
    g.times_s.push_back(static_cast<double>(k));
    g.world_from_node.push_back(s.nodes[k].session_from_node);
    g.session.push_back(s.nodes[k].session);
  }
  GraphEdge loop;
  const PlacementTie t = TrueTie(s, 30, 170);
  loop.i = t.i, loop.j = t.j, loop.i_from_j = t.i_from_j, loop.information = t.information;
  loop.family = "lidar-loop";
  g.edges.push_back(loop);
  const SessionPlacement p = PlaceGraphSessions(g, 2, {}, SessionPlacementOptions());
  EXPECT_TRUE(p.placed[0] && p.placed[1]);
  const Se2 solved = Between(g.world_from_node[30], g.world_from_node[170]);
  EXPECT_NEAR(solved.x(), t.i_from_j.x(), 1e-9);
  EXPECT_NEAR(solved.y(), t.i_from_j.y(), 1e-9);
  EXPECT_NEAR(NormalizeAngle(solved.theta() - t.i_from_j.theta()), 0.0, 1e-9);
  EXPECT_EQ(g.fixed_nodes.size(), 1u);
}

TEST(PlaceSessions, RejectsBadIndices) {
  SessionPlacementOptions options;
  EXPECT_THROW(PlaceSessions(1, {{2, Se2()}}, {}, options), std::invalid_argument);
  EXPECT_THROW(PlaceSessions(1, {{0, Se2()}}, {{0, 5, 1.0, 1.0, 0.9}}, options),
               std::invalid_argument);
  options.model = "affine";
  EXPECT_THROW(options.Check(), OptionError);
}

TEST(GaugeNodes, OneFixedNodePerConnectedComponentOfSessions) {
  PoseGraph g;
  g.world_from_node.resize(6);
  g.times_s = {0, 1, 2, 3, 4, 5};
  g.session = {0, 0, 1, 1, 2, 2};
  GraphEdge odo;
  odo.i = 0, odo.j = 1;
  g.edges.push_back(odo);
  odo.i = 4, odo.j = 5;
  g.edges.push_back(odo);
  GraphEdge radio;
  radio.type = GraphEdge::Type::kDistance;
  radio.i = 1, radio.j = 5;  // Sessions 0 and 2 are tied; session 1 is alone.
  g.edges.push_back(radio);
  EXPECT_EQ(GaugeNodes(g, 3), (std::vector<int>{0, 2}));
  EXPECT_EQ(SessionComponents(g, 3), (std::vector<int>{0, 0, 1, 1, 0, 0}));
}

}  // namespace
}  // namespace rs
