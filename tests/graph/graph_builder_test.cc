#include "pipeline/graph/graph_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <random>

#include "../io/test_util.h"
#include "pipeline/core/error.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/graph/optimize.h"
#include "pipeline/io/config.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"

namespace rs {
namespace {

// Ground truth: two laps of a 20 m x 10 m rectangle at 1 m/s, 10 Hz.
Trajectory Rectangle() {
  Trajectory gt;
  const double side[4] = {20.0, 10.0, 20.0, 10.0};
  Se2 pose;
  double t = 0.0;
  gt.push_back({t, pose});
  for (int lap = 0; lap < 2; ++lap) {
    for (int s = 0; s < 4; ++s) {
      const int steps = static_cast<int>(side[s] * 10);
      for (int k = 0; k < steps; ++k) {
        pose = pose * Se2(0.1, 0.0, 0.0);
        t += 0.1;
        gt.push_back({t, pose});
      }
      for (int k = 0; k < 10; ++k) {  // Turn on the spot by 90 deg in 1 s.
        pose = pose * Se2(0.0, 0.0, kPi / 20.0);
        t += 0.1;
        gt.push_back({t, pose});
      }
    }
  }
  return gt;
}

// Odometry integrating the true increments with a heading bias and seeded noise.
Trajectory Drift(const Trajectory& gt, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.002);
  Trajectory odo = {gt.front()};
  for (size_t k = 1; k < gt.size(); ++k) {
    const Se2 step = Between(gt[k - 1].world_from_robot, gt[k].world_from_robot);
    const Se2 noisy(step.x() * 1.02 + noise(rng), step.y() + noise(rng),
                    step.theta() * 1.03 + 0.0002 + noise(rng));
    odo.push_back({gt[k].t_s, odo.back().world_from_robot * noisy});
  }
  return odo;
}

// Exact distances between seeded random pairs of ground-truth poses closer than 8 m.
std::vector<Constraint> Distances(const Trajectory& gt, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(gt.size()) - 1);
  std::vector<Constraint> out;
  while (out.size() < 150) {
    const int a = pick(rng), b = pick(rng);
    const double d =
        (gt[a].world_from_robot.translation() - gt[b].world_from_robot.translation()).norm();
    if (std::abs(gt[a].t_s - gt[b].t_s) < 5.0 || d > 8.0) continue;
    Constraint c;
    c.type = Constraint::Type::kDistance;
    c.t_i_s = gt[a].t_s;
    c.t_j_s = gt[b].t_s;
    c.distance_m = d;
    c.sigma_m = 0.1;
    c.source = "wifi";
    out.push_back(c);
  }
  return out;
}

double PositionRmse(const Trajectory& traj, const Trajectory& gt) {
  double sum = 0.0;
  for (const StampedPose& p : traj) {
    sum +=
        (p.world_from_robot.translation() - InterpolateAt(gt, p.t_s)->translation()).squaredNorm();
  }
  return std::sqrt(sum / traj.size());
}

Trajectory Solve(const PoseGraph& built, const SolverOptions& options) {
  PoseGraph g = built;
  SolvePoseGraph(g, options);
  Trajectory out;
  for (size_t k = 0; k < g.times_s.size(); ++k) out.push_back({g.times_s[k], g.world_from_node[k]});
  return out;
}

TEST(BuildPoseGraph, ExactDistancesPullDriftingOdometryBack) {
  const Trajectory gt = Rectangle();
  const Trajectory odo = Drift(gt, 7);
  const std::vector<ConstraintFile> files = {{"wifi.json", Distances(gt, 11)}};
  GraphOptions options;
  BuildInfo info;
  const PoseGraph g = BuildPoseGraph(odo, "odometry.json", files, nullptr, options, &info);
  EXPECT_EQ(info.num_distance_edges, 150);
  EXPECT_EQ(info.num_odometry_edges, info.num_nodes - 1);
  EXPECT_GT(info.num_nodes, info.num_constraint_nodes);
  Trajectory initial;
  for (size_t k = 0; k < g.times_s.size(); ++k) {
    initial.push_back({g.times_s[k], g.world_from_node[k]});
  }
  SolverOptions solver;
  solver.losses = {{"*", "none", 1.0}};
  const Trajectory solved = Solve(g, solver);
  const double before = PositionRmse(initial, gt), after = PositionRmse(solved, gt);
  RecordProperty("odometry_rmse_m", std::to_string(before));
  RecordProperty("optimized_rmse_m", std::to_string(after));
  EXPECT_GT(before, 3.0);           // The odometry really drifts...
  EXPECT_LT(after, 0.25 * before);  // ...and the radio distances pull it back.
  EXPECT_LT(after, 0.6);
  EXPECT_EQ(solved.front().world_from_robot.x(), odo.front().world_from_robot.x());
  EXPECT_EQ(solved.front().world_from_robot.theta(), odo.front().world_from_robot.theta());
}

// distance_ends "anchored": the closures sit on the odometry nodes by lever arms, the graph has
// the nodes of the odometry alone, and the solve is as good as with a node per closure end.
TEST(BuildPoseGraph, AnchoredEndsSitOnOdometryNodesByTheirLeverArms) {
  const Trajectory gt = Rectangle();
  const Trajectory odo = Drift(gt, 7);
  const std::vector<ConstraintFile> files = {{"wifi.json", Distances(gt, 11)}};
  GraphOptions options;
  options.distance_ends = "anchored";
  options.node_spacing_m = 3.0;
  BuildInfo info, bare;
  const PoseGraph g = BuildPoseGraph(odo, "odometry.json", files, nullptr, options, &info);
  BuildPoseGraph(odo, "odometry.json", {}, nullptr, options, &bare);
  EXPECT_EQ(info.num_nodes, bare.num_nodes);  // No node for any closure end.
  EXPECT_EQ(info.num_constraint_nodes, 0);
  EXPECT_EQ(info.num_distance_edges + info.num_skipped_same_node, 150);
  EXPECT_GT(info.num_anchored_ends, 250);
  const double q2 = std::pow(options.odometry_random_walk.xy_m_per_sqrt_m, 2);
  const std::vector<double> path = CumulativeDistance(odo);
  for (const GraphEdge& e : g.edges) {
    if (e.type != GraphEdge::Type::kDistance) continue;
    const Constraint& c = files[0].constraints[e.constraint_index];
    // At the initial (odometry) estimate the ends are the odometry poses at the closure times.
    const auto [p_i, p_j] = DistanceEnds(g.world_from_node[e.i], g.world_from_node[e.j], e);
    EXPECT_NEAR((p_i - InterpolateAt(odo, c.t_i_s)->translation()).norm(), 0.0, 1e-9);
    EXPECT_NEAR((p_j - InterpolateAt(odo, c.t_j_s)->translation()).norm(), 0.0, 1e-9);
    EXPECT_LE(e.end_i_m.norm(), options.node_spacing_m + 1e-9);
    // sigma^2 grows by the lever arms' random walk: q^2 per m of path on each side.
    const double d_i = std::abs(InterpolateScalar(odo, path, c.t_i_s) -
                                InterpolateScalar(odo, path, g.times_s[e.i]));
    const double d_j = std::abs(InterpolateScalar(odo, path, c.t_j_s) -
                                InterpolateScalar(odo, path, g.times_s[e.j]));
    EXPECT_NEAR(e.sigma_m * e.sigma_m, 0.01 + q2 * (d_i + d_j), 1e-9);
  }
  SolverOptions solver;
  solver.losses = {{"*", "none", 1.0}};
  const Trajectory solved = Solve(g, solver);
  const double before = PositionRmse(solved, gt);
  EXPECT_LT(before, 0.6);  // As with a node per end (ExactDistancesPullDriftingOdometryBack).
}

// An anchored end never sits on a node of another session: at a session's last pose, with the
// next session's first node nearer in time, it is on its own session's node or its own node.
TEST(BuildPoseGraph, AnchoredEndsStayInTheirSession) {
  const Trajectory gt = Rectangle();
  const Trajectory odo = Drift(gt, 7);
  const size_t cut = odo.size() / 2;
  const std::vector<double> starts = {odo[cut].t_s};
  Constraint c;
  c.type = Constraint::Type::kDistance;
  c.t_i_s = odo[10].t_s;
  c.t_j_s = odo[cut - 1].t_s;  // The last pose of session 0.
  c.distance_m = 1.0;
  c.source = "wifi";
  GraphOptions options;
  options.distance_ends = "anchored";
  options.node_spacing_m = 3.0;
  const PoseGraph g =
      BuildPoseGraph(odo, "o.json", {{"c.json", {c}}}, nullptr, options, nullptr, starts);
  for (const GraphEdge& e : g.edges) {
    if (e.type != GraphEdge::Type::kDistance) continue;
    EXPECT_EQ(g.session[e.i], 0);
    EXPECT_EQ(g.session[e.j], 0);
  }
}

TEST(BuildPoseGraph, SegmentStartMakesAWeakGapEdge) {
  const Trajectory gt = Rectangle();
  const Trajectory odo = Drift(gt, 7);
  GraphOptions options;
  options.session_link = "gap";
  options.segment_gap_sigma_xy_m = 20.0;
  options.segment_gap_sigma_theta_rad = 0.4;
  const double start_s = odo[odo.size() / 2].t_s;
  BuildInfo info;
  const PoseGraph g = BuildPoseGraph(odo, "o.json", {}, nullptr, options, &info, {start_s});
  EXPECT_EQ(info.num_segment_gap_edges, 1);
  EXPECT_EQ(info.num_odometry_edges, info.num_nodes - 1);
  int gaps = 0;
  for (const GraphEdge& e : g.edges) {
    if (e.family != "odometry-gap") {
      EXPECT_EQ(e.family, "odometry");
      continue;
    }
    ++gaps;
    EXPECT_LT(g.times_s[e.i], start_s);
    EXPECT_GE(g.times_s[e.j], start_s);
    EXPECT_NEAR(e.information(0, 0), 1.0 / 400.0, 1e-12);
    EXPECT_NEAR(e.information(1, 1), 1.0 / 400.0, 1e-12);
    EXPECT_NEAR(e.information(2, 2), 1.0 / 0.16, 1e-9);
    // The relative pose is still the odometry's (the prior the weak edge keeps).
    const Se2 odo_rel =
        Between(*InterpolateAt(odo, g.times_s[e.i]), *InterpolateAt(odo, g.times_s[e.j]));
    EXPECT_NEAR((e.i_from_j.translation() - odo_rel.translation()).norm(), 0.0, 1e-9);
  }
  EXPECT_EQ(gaps, 1);
}

TEST(BuildPoseGraph, SessionsAreNotLinkedByDefaultAndEachUntiedOneHasAGauge) {
  const Trajectory gt = Rectangle();
  const Trajectory odo = Drift(gt, 7);
  const std::vector<double> starts = {odo[odo.size() / 3].t_s, odo[2 * odo.size() / 3].t_s};
  BuildInfo info;
  const PoseGraph g = BuildPoseGraph(odo, "o.json", {}, nullptr, GraphOptions{}, &info, starts);
  EXPECT_EQ(info.num_sessions, 3);
  EXPECT_EQ(info.num_segment_gap_edges, 0);
  EXPECT_EQ(info.num_odometry_edges, info.num_nodes - 3);  // No edge across the two starts.
  ASSERT_EQ(g.session.size(), g.times_s.size());
  for (const GraphEdge& e : g.edges) EXPECT_EQ(g.session[e.i], g.session[e.j]);
  ASSERT_EQ(g.fixed_nodes.size(), 3u);  // Nothing ties the sessions: one gauge each.
  for (int s = 0; s < 3; ++s) {
    const int k = g.fixed_nodes[s];
    EXPECT_EQ(g.session[k], s);
    EXPECT_TRUE(k == 0 || g.session[k - 1] == s - 1);  // The session's first node.
  }
  // A radio closure between sessions 0 and 2 joins them: one gauge for both.
  Constraint c;
  c.type = Constraint::Type::kDistance;
  c.t_i_s = odo[10].t_s;
  c.t_j_s = odo[odo.size() - 10].t_s;
  c.distance_m = 1.0;
  c.source = "wifi";
  const PoseGraph tied =
      BuildPoseGraph(odo, "o.json", {{"c.json", {c}}}, nullptr, GraphOptions{}, nullptr, starts);
  ASSERT_EQ(tied.fixed_nodes.size(), 2u);
  EXPECT_EQ(tied.session[tied.fixed_nodes[0]], 0);
  EXPECT_EQ(tied.session[tied.fixed_nodes[1]], 1);
}

TEST(BuildPoseGraph, DeterministicWithTwoThreads) {
  const Trajectory gt = Rectangle();
  const Trajectory odo = Drift(gt, 3);
  const PoseGraph g =
      BuildPoseGraph(odo, "odometry.json", {{"c.json", Distances(gt, 5)}}, nullptr, GraphOptions{});
  SolverOptions solver;
  solver.num_threads = 2;
  const Trajectory a = Solve(g, solver), b = Solve(g, solver);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].world_from_robot.x(), b[k].world_from_robot.x());
    EXPECT_EQ(a[k].world_from_robot.y(), b[k].world_from_robot.y());
    EXPECT_EQ(a[k].world_from_robot.theta(), b[k].world_from_robot.theta());
  }
}

TEST(BuildPoseGraph, NodesFollowSpacingAndConstraintTimes) {
  Trajectory odo;
  for (int k = 0; k <= 100; ++k) odo.push_back({0.1 * k, Se2(0.1 * k, 0.0, 0.0)});  // 1 m/s.
  Constraint c;
  c.type = Constraint::Type::kDistance;
  c.t_i_s = 0.27;
  c.t_j_s = 7.77;
  GraphOptions options;
  options.node_spacing_m = 1.95;
  BuildInfo info;
  const PoseGraph g = BuildPoseGraph(odo, "o.json", {{"c.json", {c}}}, nullptr, options, &info);
  // 0, 0.27 (constraint), 2.3, 4.3, 6.3, 7.77 (constraint), 9.8 (2.03 m after 7.77), 10.
  const std::vector<double> expected = {0.0, 0.27, 2.3, 4.3, 6.3, 7.77, 9.8, 10.0};
  ASSERT_EQ(g.times_s.size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(g.times_s[k], expected[k], 1e-9);
  EXPECT_NEAR(g.world_from_node[1].x(), 0.27, 1e-12);  // Interpolated odometry.
  EXPECT_EQ(info.num_constraint_nodes, 2);
  // Odometry edge 0.27 -> 2.3: 2.03 m, information from the random-walk model.
  const GraphEdge& e = g.edges[2];
  ASSERT_EQ(e.family, "odometry");
  EXPECT_NEAR(e.i_from_j.x(), 2.03, 1e-9);
  EXPECT_NEAR(1.0 / e.information(0, 0), 0.05 * 0.05 * 2.03 + 0.01 * 0.01, 1e-12);
}

TEST(BuildPoseGraph, ConstraintOutsideOdometryIsInputError) {
  Trajectory odo = {{10.0, Se2()}, {20.0, Se2(1, 0, 0)}};
  Constraint ok, bad;
  ok.t_i_s = 11.0;
  ok.t_j_s = 12.0;
  bad.t_i_s = 15.0;
  bad.t_j_s = 25.0;
  try {
    BuildPoseGraph(odo, "odo.json", {{"loops.json", {ok, bad}}}, nullptr, GraphOptions{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "loops.json");
    EXPECT_NE(std::string(e.what()).find("constraints[1]"), std::string::npos) << e.what();
  }
  Constraint not_psd = ok;
  not_psd.information(0, 0) = -1.0;
  EXPECT_THROW(BuildPoseGraph(odo, "odo.json", {{"x.json", {not_psd}}}, nullptr, GraphOptions{}),
               InputError);
  EXPECT_THROW(BuildPoseGraph({odo[0]}, "odo.json", {}, nullptr, GraphOptions{}), InputError);
}

TEST(BuildPoseGraph, ConstraintBetweenTwoSessionsIsInputError) {
  // Session 0 ends at 2 s, session 1 starts at 10 s: a radio closure at 5 s has no odometry
  // pose (interpolating would put it between the two frames).
  const Trajectory odo = {
      {0.0, Se2()}, {2.0, Se2(2, 0, 0)}, {10.0, Se2(50, 30, 1)}, {12.0, Se2(52, 30, 1)}};
  Constraint c;
  c.type = Constraint::Type::kDistance;
  c.t_i_s = 1.0;
  c.t_j_s = 5.0;
  c.source = "wifi";
  EXPECT_NO_THROW(BuildPoseGraph(odo, "o.json", {{"c.json", {c}}}, nullptr, GraphOptions{}));
  try {
    BuildPoseGraph(odo, "o.json", {{"c.json", {c}}}, nullptr, GraphOptions{}, nullptr, {10.0});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "c.json");
    EXPECT_NE(std::string(e.what()).find("between two sessions"), std::string::npos) << e.what();
  }
  c.t_j_s = 10.5;  // In session 1: fine.
  EXPECT_NO_THROW(
      BuildPoseGraph(odo, "o.json", {{"c.json", {c}}}, nullptr, GraphOptions{}, nullptr, {10.0}));
}

TEST(BuildPoseGraph, GapsModeOnlyBridgesTheChain) {
  Trajectory odo;
  for (int k = 0; k <= 100; ++k) odo.push_back({0.1 * k, Se2(0.1 * k, 0.0, 0.0)});
  std::vector<Constraint> chain;
  for (int k = 0; k < 10; ++k) {
    if (k == 5) continue;  // The ICP chain breaks between 5 s and 6 s.
    Constraint c;
    c.t_i_s = k;
    c.t_j_s = k + 1;
    c.i_from_j = Se2(1.0, 0.0, 0.0);
    c.source = "icp";
    chain.push_back(c);
  }
  std::vector<Constraint> radio(1);
  radio[0].type = Constraint::Type::kDistance;
  radio[0].t_i_s = 2.5;
  radio[0].t_j_s = 7.5;
  radio[0].distance_m = 5.0;
  GraphOptions options;
  options.node_spacing_m = options.node_spacing_s = options.node_spacing_rad = 100.0;
  BuildInfo all, gaps;
  const std::vector<ConstraintFile> files = {{"icp.json", chain}, {"wifi.json", radio}};
  BuildPoseGraph(odo, "o.json", files, nullptr, options, &all);
  EXPECT_EQ(all.num_nodes, 13);  // 0..10 and 2.5, 7.5.
  EXPECT_EQ(all.num_odometry_edges, 12);
  options.odometry_edges = "gaps";
  const PoseGraph g = BuildPoseGraph(odo, "o.json", files, nullptr, options, &gaps);
  // 2 -> 2.5 and 7 -> 7.5 (radio nodes hang off the chain), 5 -> 6 (the chain's gap).
  EXPECT_EQ(gaps.num_odometry_edges, 3);
  std::vector<std::pair<double, double>> odometry_edges;
  for (const GraphEdge& e : g.edges) {
    if (e.family == "odometry") odometry_edges.push_back({g.times_s[e.i], g.times_s[e.j]});
  }
  const std::vector<std::pair<double, double>> expected = {{2.0, 2.5}, {5.0, 6.0}, {7.0, 7.5}};
  EXPECT_EQ(odometry_edges, expected);
  // Still solvable: every node is connected.
  PoseGraph solved = g;
  EXPECT_TRUE(SolvePoseGraph(solved, SolverOptions{}).usable);
  EXPECT_NEAR(solved.world_from_node.back().x(), 10.0, 1e-6);
}

TEST(BuildPoseGraph, InitialTrajectoryIsInterpolatedAndExtended) {
  Trajectory odo;
  for (int k = 0; k <= 10; ++k) odo.push_back({1.0 * k, Se2(1.0 * k, 0.0, 0.0)});
  // Initial guess covers 0..5 s only, shifted by 1 m in y.
  const Trajectory initial = {{0.0, Se2(0, 1, 0)}, {5.0, Se2(5, 1, kPi / 2)}};
  GraphOptions options;
  const PoseGraph g = BuildPoseGraph(odo, "o.json", {}, &initial, options);
  ASSERT_EQ(g.times_s.size(), 11u);
  EXPECT_NEAR(g.world_from_node[0].y(), 1.0, 1e-12);
  EXPECT_NEAR(g.world_from_node[5].theta(), kPi / 2, 1e-12);
  // Beyond 5 s: the initial end pose moved on by the odometry (1 m/s forward = +y now).
  EXPECT_NEAR(g.world_from_node[10].x(), 5.0, 1e-9);
  EXPECT_NEAR(g.world_from_node[10].y(), 6.0, 1e-9);
}

TEST(OptimizeOptions, ChecksLossSpecs) {
  OptimizeOptions o;
  EXPECT_NO_THROW(o.Check());
  o.robust_losses = {"wifi:huber"};
  EXPECT_THROW(o.Check(), OptionError);
  o.robust_losses = {"wifi:huber:1"};
  o.graph.odometry_edges = "some";
  EXPECT_THROW(o.Check(), OptionError);
  const OptimizeOptions defaults;
  EXPECT_EQ(defaults.Solver().losses.size(), 5u);
  o = OptimizeOptions();
  o.robust_losses = {"wifi:gnc:3"};
  EXPECT_NO_THROW(o.Check());
  o.robust_losses = {"wifi:gnc"};  // gnc needs its threshold.
  EXPECT_THROW(o.Check(), OptionError);
}

TEST(RunOptimize, ValuesInByteIdenticalTrajectoryOut) {
  const std::string dir = TestDir();
  const Trajectory gt = Rectangle();
  Provenance p;
  p.tool = "test";
  OptimizeInputs in;
  in.odometry = Drift(gt, 7);
  in.odometry_source = "odometry.json";
  in.constraints = {{"wifi.json", Distances(gt, 11)}};
  OptimizeOptions options;
  options.num_threads = 2;
  std::string bytes[2];
  for (int run = 0; run < 2; ++run) {
    const OptimizeResult r = RunOptimize(in, options);
    EXPECT_EQ(r.summary.termination, "CONVERGENCE");
    EXPECT_LT(r.summary.final_cost, 0.05 * r.summary.initial_cost);
    Provenance out = p;
    out.extra_json.emplace_back("optimization", OptimizeSummaryJson(r));
    const std::string path = dir + "/traj" + std::to_string(run) + ".json";
    WriteTrajectoryJson(path, r.trajectory, out);
    std::ifstream file(path, std::ios::binary);
    bytes[run].assign(std::istreambuf_iterator<char>(file), {});
    const Json summary = ReadJsonFile(path)["provenance"]["optimization"];
    EXPECT_EQ(summary["families"]["wifi"]["num_edges"], 150);
    EXPECT_EQ(summary["num_distance_edges"], 150);
  }
  EXPECT_EQ(bytes[0], bytes[1]);
  // Restarting from the optimized trajectory (--initial) stays at the solution.
  const Trajectory first = ReadTrajectoryJson(dir + "/traj0.json");
  OptimizeInputs restart = in;
  restart.initial = first;
  const OptimizeResult again = RunOptimize(restart, options);
  ASSERT_EQ(again.trajectory.size(), first.size());
  for (size_t k = 0; k < first.size(); ++k) {
    EXPECT_NEAR(again.trajectory[k].world_from_robot.x(), first[k].world_from_robot.x(), 1e-3);
  }
  // With a fixed kernel (one solve, so initial and final cost share the loss) the restart's
  // cost does not move either. (GNC's initial_cost is that of its least-squares first solve.)
  OptimizeOptions fixed = options;
  fixed.robust_losses = {"odometry:none", "*:cauchy:2"};
  restart.initial = RunOptimize(in, fixed).trajectory;
  const OptimizeResult f_again = RunOptimize(restart, fixed);
  EXPECT_NEAR(f_again.summary.initial_cost, f_again.summary.final_cost,
              1e-3 * f_again.summary.final_cost);
  // An empty initial trajectory names its source.
  restart.initial = Trajectory();
  restart.initial_source = "empty.json";
  try {
    RunOptimize(restart, options);
    FAIL() << "accepted an empty initial trajectory";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "empty.json");
  }
  // A constraint outside the odometry names the constraints file.
  std::vector<Constraint> late = Distances(gt, 11);
  late[3].t_j_s = gt.back().t_s + 5.0;
  OptimizeInputs with_late = in;
  with_late.constraints.push_back({"late.json", late});
  try {
    RunOptimize(with_late, options);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "late.json");
    EXPECT_NE(std::string(e.what()).find("constraints[3]"), std::string::npos);
  }
  // Sources: only the named ones reach the graph; `used` lists them, concatenated.
  OptimizeOptions icp_only = options;
  icp_only.sources = {"icp"};
  std::vector<Constraint> used;
  const OptimizeResult none = RunOptimize(with_late, icp_only, &used);
  EXPECT_TRUE(used.empty());
  EXPECT_EQ(none.build.num_distance_edges, 0);
  RunOptimize(in, options, &used);
  EXPECT_EQ(used.size(), 150u);
}

// The pose graph's odometry noise is the random-walk model under its own key; the old shared
// key odometry_noise (also the name of LiDAR odometry's fallback model) is rejected.
TEST(GraphOptions, OdometryRandomWalkHasItsOwnKey) {
  const std::string dir = TestDir();
  WriteText(dir + "/walk.yaml",
            "optimize:\n  graph:\n    odometry_random_walk:\n      xy_floor_m: 0.03\n");
  const OptimizeOptions o = LoadOptions<OptimizeOptions>(dir + "/walk.yaml", "optimize");
  EXPECT_EQ(o.graph.odometry_random_walk.xy_floor_m, 0.03);
  // No path, no turn: only the floors, 1 / 0.03^2 and 1 / 0.002^2.
  const Eigen::Matrix3d info = o.graph.odometry_random_walk.Information(0.0, 0.0);
  EXPECT_NEAR(info(0, 0), 1.0 / (0.03 * 0.03), 1e-6);
  EXPECT_NEAR(info(2, 2), 1.0 / (0.002 * 0.002), 1e-3);
  // 4 m of path: sigma_xy^2 = 0.05^2 * 4 + 0.03^2.
  EXPECT_NEAR(o.graph.odometry_random_walk.Information(4.0, 0.0)(1, 1), 1.0 / (0.01 + 0.0009),
              1e-9);
  WriteText(dir + "/old.yaml",
            "optimize:\n  graph:\n    odometry_noise:\n      xy_floor_m: 0.03\n");
  EXPECT_THROW(LoadOptions<OptimizeOptions>(dir + "/old.yaml", "optimize"), InputError);
}

}  // namespace
}  // namespace rs
