#include "pipeline/graph/robust.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pipeline/graph/optimize.h"

namespace rs {
namespace {

// A WiFi distance closure of 0.5 m (sigma 0.5 m) between nodes i and j.
GraphEdge WifiClosure(int i, int j) {
  GraphEdge e;
  e.type = GraphEdge::Type::kDistance;
  e.i = i;
  e.j = j;
  e.distance_m = 0.5;
  e.sigma_m = 0.5;
  e.family = "wifi";
  return e;
}

TEST(TlsWeight, OneInsideZeroOutsideGraduatedBetween) {
  const double c = 3.0, mu = 1.0;
  // Inner bound mu/(mu+1) c^2 = 4.5, outer (mu+1)/mu c^2 = 18.
  EXPECT_EQ(TlsWeight(2.0, c, mu), 1.0);
  EXPECT_EQ(TlsWeight(4.5, c, mu), 0.0);
  const double r = 3.0;  // r^2 = 9: w = c sqrt(2) / 3 - 1.
  EXPECT_NEAR(TlsWeight(r, c, mu), std::sqrt(2.0) - 1.0, 1e-12);
  // Continuous at both bounds.
  EXPECT_NEAR(TlsWeight(std::sqrt(4.5) + 1e-9, c, mu), 1.0, 1e-6);
  EXPECT_NEAR(TlsWeight(std::sqrt(18.0) - 1e-9, c, mu), 0.0, 1e-6);
  // mu -> infinity: the TLS cost itself (1 below c, 0 above).
  EXPECT_NEAR(TlsWeight(2.99, c, 1e8), 1.0, 1e-9);
  EXPECT_NEAR(TlsWeight(3.01, c, 1e8), 0.0, 1e-9);
}

TEST(TlsInitialMu, FromLargestResidual) {
  EXPECT_NEAR(TlsInitialMu(10.0, 2.0), 4.0 / (200.0 - 4.0), 1e-12);
  EXPECT_EQ(TlsInitialMu(1.0, 2.0), 1e6);  // 2 r^2 <= c^2: nothing to graduate.
}

// Two laps of a 20 m x 10 m rectangle at 1 m steps. Odometry steps carry a heading bias, so
// the dead-reckoned second lap drifts; true closures join each second-lap node to the same
// place of the first lap; false ones join random places more than 10 m apart.
struct Scenario {
  PoseGraph graph;
  std::vector<Se2> truth;
  std::vector<bool> is_false;  // Per edge.
};

Scenario TwoLaps(double false_share, unsigned seed) {
  Scenario s;
  std::vector<Se2> lap;
  for (int x = 0; x < 20; ++x) lap.emplace_back(x, 0, 0);
  for (int y = 0; y < 10; ++y) lap.emplace_back(20, y, kPi / 2);
  for (int x = 20; x > 0; --x) lap.emplace_back(x, 10, kPi);
  for (int y = 10; y > 0; --y) lap.emplace_back(0, y, -kPi / 2);
  const int n_lap = static_cast<int>(lap.size());
  s.truth = lap;
  s.truth.insert(s.truth.end(), lap.begin(), lap.end());
  const int n = static_cast<int>(s.truth.size());
  Se2 odo = s.truth[0];
  for (int k = 0; k < n; ++k) {
    s.graph.times_s.push_back(k);
    if (k > 0) {
      const Se2 step = Between(s.truth[k - 1], s.truth[k]);
      odo = odo * Se2(step.x(), step.y(), step.theta() + 0.008);  // Heading bias.
      GraphEdge e;
      e.i = k - 1;
      e.j = k;
      e.family = "odometry";
      e.i_from_j = Se2(step.x(), step.y(), step.theta() + 0.008);
      e.information = Eigen::Vector3d(400.0, 400.0, 400.0).asDiagonal();
      s.graph.edges.push_back(e);
      s.is_false.push_back(false);
    }
    s.graph.world_from_node.push_back(odo);
  }
  int n_true = 0;
  for (int k = n_lap; k < n; k += 2) {
    s.graph.edges.push_back(WifiClosure(k - n_lap, k));
    s.is_false.push_back(false);
    ++n_true;
  }
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> node(0, n - 1);
  const int n_false = static_cast<int>(std::lround(false_share / (1 - false_share) * n_true));
  for (int f = 0; f < n_false;) {
    GraphEdge e;
    e.type = GraphEdge::Type::kDistance;
    e.i = node(rng);
    e.j = node(rng);
    if (e.i == e.j || (s.truth[e.i].translation() - s.truth[e.j].translation()).norm() < 10) {
      continue;
    }
    e.distance_m = 0.5;
    e.sigma_m = 0.5;
    e.family = "wifi";
    s.graph.edges.push_back(e);
    s.is_false.push_back(true);
    ++f;
  }
  return s;
}

double MeanError(const PoseGraph& g, const std::vector<Se2>& truth) {
  double sum = 0.0;
  for (size_t k = 0; k < truth.size(); ++k) {
    sum += (g.world_from_node[k].translation() - truth[k].translation()).norm();
  }
  return sum / truth.size();
}

SolverOptions Losses(const std::string& wifi) {
  SolverOptions o;
  LossSpec odo{"odometry", "none", 1.0}, radio;
  EXPECT_TRUE(ParseLossSpec(wifi, &radio));
  o.losses = {odo, radio};
  return o;
}

TEST(SolveRobust, GncRejectsFalseClosuresThatLeastSquaresFollows) {
  // The clean graph (true closures only) solved by least squares: the target.
  PoseGraph clean = TwoLaps(0.0, 1).graph;
  const std::vector<Se2> truth = TwoLaps(0.0, 1).truth;
  const double odometry_error = MeanError(clean, truth);
  SolvePoseGraph(clean, Losses("wifi:none"));
  const double e_clean = MeanError(clean, truth);
  EXPECT_GT(odometry_error, 2.0);
  EXPECT_LT(e_clean, 0.25 * odometry_error);
  GncOptions plain_final;
  plain_final.final_cauchy_scale = 0.0;  // Inlier problem = the clean least squares.
  for (unsigned seed : {1u, 2u, 3u}) {
    Scenario base = TwoLaps(0.5, seed);
    PoseGraph ls = base.graph, gnc = base.graph;
    RobustReport report;
    SolveRobust(ls, Losses("wifi:none"), plain_final, &report);
    EXPECT_EQ(report.outer_iterations, 0);
    const SolveSummary s = SolveRobust(gnc, Losses("wifi:gnc:3"), plain_final, &report);
    EXPECT_TRUE(s.usable);
    EXPECT_GT(report.outer_iterations, 1);
    const double e_ls = MeanError(ls, base.truth);
    const double e_gnc = MeanError(gnc, base.truth);
    EXPECT_NEAR(e_gnc, e_clean, 0.05) << "seed " << seed;
    EXPECT_GT(e_ls, 2.0 * e_clean) << "seed " << seed;
    int false_kept = 0, true_rejected = 0, n_false = 0, n_true = 0;
    for (size_t k = 0; k < gnc.edges.size(); ++k) {
      if (gnc.edges[k].family != "wifi") {
        EXPECT_EQ(report.weights[k], 1.0);
        continue;
      }
      EXPECT_TRUE(report.weights[k] == 0.0 || report.weights[k] == 1.0);
      (base.is_false[k] ? n_false : n_true) += 1;
      if (base.is_false[k] && report.weights[k] > 0.5) ++false_kept;
      if (!base.is_false[k] && report.weights[k] < 0.5) ++true_rejected;
    }
    EXPECT_EQ(false_kept, 0) << "seed " << seed;
    EXPECT_LE(true_rejected, n_true / 10) << "seed " << seed;
    ASSERT_EQ(report.families.size(), 1u);
    EXPECT_EQ(report.families[0].num_kept + report.families[0].num_rejected, n_true + n_false);
  }
}

TEST(SolveRobust, CappedInitialMuStartsTheGraduationLower) {
  // gnc.max_initial_mu caps Remark 5's mu_0 (which hangs on the one largest residual): the
  // graduation starts lower and takes more steps. On the clean graph it keeps every true
  // closure; with half false closures it still rejects every false one.
  GncOptions yang, capped;
  yang.final_cauchy_scale = capped.final_cauchy_scale = 0.0;
  capped.max_initial_mu = 1e-5;
  Scenario clean = TwoLaps(0.0, 1);
  PoseGraph a = clean.graph;
  RobustReport ra;
  ASSERT_TRUE(SolveRobust(a, Losses("wifi:gnc:3"), capped, &ra).usable);
  ASSERT_EQ(ra.families.size(), 1u);
  EXPECT_EQ(ra.families[0].num_rejected, 0);
  Scenario noisy = TwoLaps(0.5, 2);
  PoseGraph b = noisy.graph, c = noisy.graph;
  RobustReport rb, rc;
  ASSERT_TRUE(SolveRobust(b, Losses("wifi:gnc:3"), yang, &rb).usable);
  ASSERT_TRUE(SolveRobust(c, Losses("wifi:gnc:3"), capped, &rc).usable);
  EXPECT_GT(rc.outer_iterations, rb.outer_iterations + 5);  // The cap binds.
  int false_kept = 0;
  for (size_t k = 0; k < c.edges.size(); ++k)
    false_kept += noisy.is_false[k] && rc.weights[k] > 0.5;
  EXPECT_EQ(false_kept, 0);
  EXPECT_NEAR(MeanError(c, noisy.truth), MeanError(b, noisy.truth), 0.05);
  GncOptions bad;
  bad.max_initial_mu = -1.0;
  EXPECT_ANY_THROW(bad.Check());
}

TEST(SolveRobust, CappedReweightingStepsReachTheSameInliers) {
  // gnc.max_inner_iterations bounds each re-weighting solve; the final solves still converge, so
  // the kept closures and the estimate match the uncapped GNC on the false-closure graph.
  GncOptions uncapped, capped;
  uncapped.final_cauchy_scale = capped.final_cauchy_scale = 0.0;
  uncapped.max_inner_iterations = 0;
  capped.max_inner_iterations = 10;
  for (unsigned seed : {1u, 2u}) {
    Scenario base = TwoLaps(0.5, seed);
    PoseGraph a = base.graph, b = base.graph;
    RobustReport ra, rb;
    const SolveSummary sa = SolveRobust(a, Losses("wifi:gnc:3"), uncapped, &ra);
    const SolveSummary sb = SolveRobust(b, Losses("wifi:gnc:3"), capped, &rb);
    ASSERT_TRUE(sa.usable && sb.usable);
    EXPECT_EQ(sb.termination, "CONVERGENCE") << "seed " << seed;
    EXPECT_LT(sb.iterations, sa.iterations) << "seed " << seed;  // The cap binds.
    int differ = 0;
    for (size_t k = 0; k < ra.weights.size(); ++k) differ += ra.weights[k] != rb.weights[k];
    EXPECT_LE(differ, 2) << "seed " << seed;
    EXPECT_NEAR(MeanError(b, base.truth), MeanError(a, base.truth), 0.05) << "seed " << seed;
  }
  GncOptions bad;
  bad.max_inner_iterations = -1;
  EXPECT_ANY_THROW(bad.Check());
}

TEST(SolveRobust, CappedFirstSolveAndGncOnlyFinalStartKeepTheInliers) {
  // gnc.max_first_iterations bounds the least-squares solve that starts the graduation;
  // gnc.final_start "gnc" drops the cold final solve from the initial values (one solve fewer).
  // On the false-closure graph both keep the uncapped GNC's inliers and its estimate.
  GncOptions both, gnc_only, first_capped;
  both.final_cauchy_scale = gnc_only.final_cauchy_scale = first_capped.final_cauchy_scale = 0.0;
  gnc_only.final_start = "gnc";
  first_capped.max_first_iterations = 2;
  for (unsigned seed : {1u, 2u}) {
    Scenario base = TwoLaps(0.5, seed);
    PoseGraph a = base.graph, b = base.graph, c = base.graph;
    RobustReport ra, rb, rc;
    const SolveSummary sa = SolveRobust(a, Losses("wifi:gnc:3"), both, &ra);
    const SolveSummary sb = SolveRobust(b, Losses("wifi:gnc:3"), gnc_only, &rb);
    const SolveSummary sc = SolveRobust(c, Losses("wifi:gnc:3"), first_capped, &rc);
    ASSERT_TRUE(sa.usable && sb.usable && sc.usable);
    EXPECT_EQ(rb.outer_iterations, ra.outer_iterations - 1) << "seed " << seed;
    EXPECT_LT(sb.iterations, sa.iterations) << "seed " << seed;
    EXPECT_EQ(rb.weights, ra.weights) << "seed " << seed;
    EXPECT_NEAR(MeanError(b, base.truth), MeanError(a, base.truth), 0.05) << "seed " << seed;
    int false_kept = 0, differ = 0;
    for (size_t k = 0; k < rc.weights.size(); ++k) {
      false_kept += base.is_false[k] && rc.weights[k] > 0.5;
      differ += rc.weights[k] != ra.weights[k];
    }
    EXPECT_EQ(false_kept, 0) << "seed " << seed;
    EXPECT_LE(differ, 2) << "seed " << seed;
    EXPECT_NE(sc.iterations, sa.iterations) << "seed " << seed;  // The cap binds.
    EXPECT_NEAR(MeanError(c, base.truth), MeanError(a, base.truth), 0.05) << "seed " << seed;
  }
  GncOptions bad_first, bad_start;
  bad_first.max_first_iterations = -1;
  bad_start.final_start = "cold";
  EXPECT_ANY_THROW(bad_first.Check());
  EXPECT_ANY_THROW(bad_start.Check());
}

TEST(SolveRobust, StartAtInitialKeepsTheTrustedEstimate) {
  // The clean graph's least-squares solution is the trusted estimate (as WiFi SLAM seeds the
  // fused graph). The graph to solve adds an alias: every second-lap node also "matches" the
  // first-lap place 8 m further on, consistent closures outnumbering the true ones 2:1.
  Scenario base = TwoLaps(0.0, 1);
  PoseGraph clean = base.graph;
  SolvePoseGraph(clean, Losses("wifi:none"));
  const double e_clean = MeanError(clean, base.truth);
  const int n_lap = static_cast<int>(base.truth.size()) / 2;
  for (int k = n_lap; k < 2 * n_lap; ++k) {
    base.graph.edges.push_back(WifiClosure((k - n_lap + 8) % n_lap, k));
    base.is_false.push_back(true);
  }
  base.graph.world_from_node = clean.world_from_node;
  GncOptions from_initial;
  from_initial.final_cauchy_scale = 0.0;
  from_initial.start = "initial";
  PoseGraph a = base.graph, b = base.graph;
  RobustReport report;
  EXPECT_TRUE(SolveRobust(a, Losses("wifi:gnc:3"), from_initial, &report).usable);
  EXPECT_EQ(report.outer_iterations, 3);  // One decision and solve, the two final solves.
  EXPECT_NEAR(MeanError(a, base.truth), e_clean, 0.02);
  for (size_t k = 0; k < a.edges.size(); ++k) {
    if (base.is_false[k]) {
      EXPECT_EQ(report.weights[k], 0.0) << "edge " << k;
    }
  }
  // Least squares first, from the same estimate: the alias pulls it away.
  GncOptions yang = from_initial;
  yang.start = "least_squares";
  SolveRobust(b, Losses("wifi:gnc:3"), yang, &report);
  EXPECT_GT(MeanError(b, base.truth), e_clean + 0.5);
  yang.start = "first";
  EXPECT_THROW(yang.Check(), OptionError);
}

TEST(SolveRobust, GraduatedAdmissionByBandsOutlastsAConsistentAlias) {
  // The alias of the test above (consistent closures outnumbering the true ones 2:1), now
  // less similar than the true closures (0.82 against 0.97), solved from the odometry.
  Scenario base = TwoLaps(0.0, 1);
  PoseGraph clean = base.graph;
  SolvePoseGraph(clean, Losses("wifi:none"));
  const double e_clean = MeanError(clean, base.truth);
  std::vector<double> similarity;
  for (const GraphEdge& e : base.graph.edges) similarity.push_back(e.family == "wifi" ? 0.97 : 0);
  const int n_lap = static_cast<int>(base.truth.size()) / 2;
  for (int shift : {8, 9}) {
    for (int k = n_lap; k < 2 * n_lap; k += 2) {
      base.graph.edges.push_back(WifiClosure((k - n_lap + shift) % n_lap, k));
      base.is_false.push_back(true);
      similarity.push_back(0.82);
    }
  }
  GncOptions bands;
  bands.final_cauchy_scale = 0.0;
  bands.start = "least_squares";
  bands.admission_step = 0.05;
  PoseGraph a = base.graph, b = base.graph;
  RobustReport report;
  EXPECT_TRUE(SolveRobust(a, Losses("wifi:gnc:3"), bands, &report, similarity).usable);
  EXPECT_NEAR(MeanError(a, base.truth), e_clean, 0.05);
  for (size_t k = 0; k < a.edges.size(); ++k) {
    if (a.edges[k].family != "wifi") continue;
    EXPECT_EQ(report.weights[k], base.is_false[k] ? 0.0 : 1.0) << "edge " << k;
  }
  // All at once (admission off, or no similarities known): the alias wins.
  GncOptions at_once = bands;
  at_once.admission_step = 0.0;
  SolveRobust(b, Losses("wifi:gnc:3"), at_once, &report, similarity);
  EXPECT_GT(MeanError(b, base.truth), e_clean + 0.5);
  bands.admission_step = 0.001;
  EXPECT_THROW(bands.Check(), OptionError);
}

// The scenario's WiFi edges as constraints (times = node times) with constraint_index set, and
// its dead-reckoned odometry as a trajectory: the inputs of EdgeSupport.
std::vector<ConstraintFile> AsConstraints(PoseGraph& graph, Trajectory* odometry) {
  std::vector<ConstraintFile> files(1);
  for (GraphEdge& e : graph.edges) {
    if (e.family != "wifi") continue;
    Constraint c;
    c.type = Constraint::Type::kDistance;
    c.t_i_s = graph.times_s[e.i];
    c.t_j_s = graph.times_s[e.j];
    c.distance_m = e.distance_m;
    c.sigma_m = e.sigma_m;
    c.source = "wifi";
    e.constraint_index = static_cast<int>(files[0].constraints.size());
    files[0].constraints.push_back(c);
  }
  for (size_t k = 0; k < graph.times_s.size(); ++k) {
    odometry->push_back({graph.times_s[k], graph.world_from_node[k]});
  }
  return files;
}

TEST(SolveRobust, ConsistencyTestRejectsIsolatedClosuresBeforeTheSolve) {
  // 50 % random false closures: the run of true closures along both laps supports each of
  // them, the random ones stand alone (radio_loops' sequence test, applied by EdgeSupport).
  // The 60 m lap is short: a window of 4.5 m holds two true neighbours either side.
  GncOptions gnc;
  gnc.final_cauchy_scale = 0.0;
  gnc.consistency.method = "sequence";
  gnc.consistency.window_m = 4.5;
  for (unsigned seed : {1u, 2u, 3u}) {
    Scenario base = TwoLaps(0.5, seed);
    Trajectory odometry;
    const std::vector<ConstraintFile> files = AsConstraints(base.graph, &odometry);
    const std::vector<int> support = EdgeSupport(base.graph, files, odometry, gnc.consistency);
    int false_supported = 0, false_unsupported = 0, true_unsupported = 0, n_false = 0;
    for (size_t k = 0; k < support.size(); ++k) {
      if (base.graph.edges[k].family != "wifi") {
        EXPECT_EQ(support[k], -1);  // Odometry: not a distance constraint, not tested.
        continue;
      }
      // Not judged (radio::kNotJudged): an end within window_m of the path's start or end.
      EXPECT_GE(support[k], radio::kNotJudged);
      n_false += base.is_false[k];
      false_supported += base.is_false[k] && support[k] >= 2;
      false_unsupported += base.is_false[k] && support[k] >= 0 && support[k] < 2;
      true_unsupported += !base.is_false[k] && support[k] >= 0 && support[k] < 2;
    }
    EXPECT_EQ(true_unsupported, 0) << "seed " << seed;
    EXPECT_LE(false_supported, n_false / 10) << "seed " << seed;
    EXPECT_GE(false_unsupported, n_false * 7 / 10) << "seed " << seed;
    for (const std::string mode : {"reject", "admit", "warm_start"}) {
      gnc.unsupported = mode;
      PoseGraph g = base.graph;
      RobustReport report;
      EXPECT_TRUE(SolveRobust(g, Losses("wifi:gnc:3"), gnc, &report, {}, support).usable);
      ASSERT_EQ(report.families.size(), 1u);
      EXPECT_EQ(report.families[0].num_unsupported, false_unsupported) << mode;
      for (size_t k = 0; k < g.edges.size(); ++k) {
        if (base.is_false[k]) {
          EXPECT_EQ(report.weights[k], 0.0) << mode << " seed " << seed << " edge " << k;
        }
      }
    }
  }
  // Method none: every edge untested (-1), nothing left out.
  Scenario base = TwoLaps(0.5, 1);
  Trajectory odometry;
  const std::vector<ConstraintFile> files = AsConstraints(base.graph, &odometry);
  for (int s : EdgeSupport(base.graph, files, odometry, radio::ConsistencyOptions{})) {
    EXPECT_EQ(s, -1);
  }
  gnc.unsupported = "drop";
  EXPECT_THROW(gnc.Check(), OptionError);
  gnc.unsupported = "reject";
  gnc.consistency.min_support = 0;
  EXPECT_THROW(gnc.Check(), OptionError);
}

TEST(SolveRobust, WithoutGncFamilyIsOneSolve) {
  Scenario base = TwoLaps(0.0, 1);
  PoseGraph a = base.graph, b = base.graph;
  RobustReport report;
  const GncOptions defaults;
  const SolveSummary sa = SolveRobust(a, Losses("wifi:cauchy:2"), defaults, &report);
  const SolveSummary sb = SolvePoseGraph(b, Losses("wifi:cauchy:2"));
  EXPECT_EQ(report.outer_iterations, 0);
  EXPECT_TRUE(report.families.empty());
  EXPECT_EQ(sa.iterations, sb.iterations);
  for (size_t k = 0; k < a.world_from_node.size(); ++k) {
    EXPECT_NEAR((a.world_from_node[k].translation() - b.world_from_node[k].translation()).norm(),
                0.0, 1e-9);
  }
}

TEST(SolvePoseGraph, ZeroWeightEdgeIsLeftOut) {
  Scenario s = TwoLaps(0.0, 1);
  PoseGraph with_false = s.graph;
  GraphEdge e;
  e.type = GraphEdge::Type::kDistance;
  e.i = 5;
  e.j = 15;
  e.distance_m = 0.0;
  e.sigma_m = 0.1;
  e.family = "wifi";
  e.weight = 0.0;
  with_false.edges.push_back(e);
  PoseGraph clean = s.graph;
  SolvePoseGraph(with_false, Losses("wifi:none"));
  SolvePoseGraph(clean, Losses("wifi:none"));
  EXPECT_NEAR(MeanError(with_false, s.truth), MeanError(clean, s.truth), 1e-6);
  // Weight 1 for the same edge pulls nodes 5 and 15 (10 m apart) together.
  with_false.edges.back().weight = 1.0;
  with_false.world_from_node = s.graph.world_from_node;
  SolvePoseGraph(with_false, Losses("wifi:none"));
  EXPECT_GT(MeanError(with_false, s.truth), MeanError(clean, s.truth) + 0.5);
}

TEST(OptimizeFailure, UnusableOrNonFiniteIsAFailure) {
  OptimizeResult r;
  r.summary.usable = true;
  r.summary.termination = "CONVERGENCE";
  r.summary.initial_cost = 10.0;
  r.summary.final_cost = 1.0;
  r.trajectory = {{0.0, Se2(0, 0, 0)}, {1.0, Se2(1, 0, 0)}};
  EXPECT_EQ(OptimizeFailure(r), "");
  OptimizeResult bad = r;
  bad.summary.usable = false;
  bad.summary.termination = "FAILURE";
  EXPECT_NE(OptimizeFailure(bad).find("FAILURE"), std::string::npos);
  bad = r;
  bad.summary.final_cost = std::nan("");
  EXPECT_NE(OptimizeFailure(bad).find("not finite"), std::string::npos);
  bad = r;
  bad.trajectory[1].world_from_robot = Se2(std::nan(""), 0, 0);
  EXPECT_NE(OptimizeFailure(bad).find("t = 1"), std::string::npos);
}

// The decisions file's whitened_residual is the closure's residual at the solved node poses: a
// 20 m line of odometry sampled every 0.1 m (many more odometry poses than graph nodes) and one
// closure claiming its ends 18 m apart.
TEST(ClosureDecisions, WhitenedResidualAtTheSolvedNodePoses) {
  OptimizeInputs in;
  for (int k = 0; k <= 200; ++k) in.odometry.push_back({0.1 * k, Se2(0.1 * k, 0.0, 0.0)});
  in.odometry_source = "odometry.json";
  Constraint c;
  c.type = Constraint::Type::kDistance;
  c.source = "wifi";
  c.t_i_s = 0.0;
  c.t_j_s = 20.0;
  c.distance_m = 18.0;
  c.sigma_m = 1.0;
  in.constraints = {{"closures.json", {c}}};
  std::vector<Constraint> used;
  const OptimizeOptions options;
  const OptimizeResult r = RunOptimize(in, options, &used);
  ASSERT_GT(r.trajectory.size(), r.solved_graph.world_from_node.size());
  const double solved_m = (r.trajectory.back().world_from_robot.translation() -
                           r.trajectory.front().world_from_robot.translation())
                              .norm();
  EXPECT_GT(solved_m, 18.0);
  EXPECT_LT(solved_m, 20.0);
  const std::vector<Constraint> decisions = ClosureDecisions(r, used, options.distance_epsilon_m);
  ASSERT_EQ(decisions.size(), 1u);
  double residual = -1.0;
  for (const auto& [name, value] : decisions[0].attributes) {
    if (name == "whitened_residual") residual = value;
  }
  EXPECT_NEAR(residual, solved_m - 18.0, 1e-3);
}

}  // namespace
}  // namespace rs
