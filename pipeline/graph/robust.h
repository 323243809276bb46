// Robust back-end for false loop closures: graduated non-convexity with a truncated
// least-squares cost (GNC-TLS, Yang, Antonante, Tzoumas and Carlone, "Graduated
// Non-Convexity for Robust Spatial Perception", RA-L 2020). An outer loop around
// SolvePoseGraph re-weights the edges of the families whose loss is "gnc"; the other
// families keep their fixed loss (none / huber / cauchy) and weight 1.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"
#include "pipeline/graph/graph_builder.h"
#include "pipeline/graph/pose_graph.h"
#include "pipeline/radio/consistency.h"

namespace rs {

struct GncOptions {
  double mu_step = 1.4;           // mu <- mu * mu_step per outer iteration (Yang et al.: 1.4)
  int max_outer_iterations = 60;  // bound on the re-weighting steps
  // Minimizer iterations per re-weighting step (0 = the solver's max_iterations). Each step
  // only moves the estimate towards the next weights' minimum, and the final solves on the
  // binarised weights run to convergence, so the steps need not converge. Too small a cap lets
  // the weights run ahead of the estimate (with 2, GNC on the two-lap false-closure graph of
  // tests/graph/robust_test.cc keeps false closures; 10 keeps the same inliers there). The
  // measurements behind the default are in the closing note of issue 15 (by hand).
  int max_inner_iterations = 10;
  // Minimizer iterations of the first solve, whose residuals only start the graduation (0 = the
  // solver's max_iterations). With many false closures the least-squares problem is badly
  // conditioned and LM crawls. Off by default: a cap changes the start, and so the GNC path.
  int max_first_iterations = 0;
  // Upper bound on the initial control parameter (0 = none): mu_0 = min(Yang et al.'s
  // c^2 / (2 r_max^2 - c^2), this). Remark 5's mu_0 hangs on the one largest residual, so a
  // graph without gross outliers starts nearly at the TLS cost and graduates little, while
  // one with outliers starts far lower. Off by default: with initial_cauchy_scale 1 it evened
  // out the building world's false-closure study (clean and injected runs alike), but that
  // Cauchy start moved CARMEN intel's WiFi SLAM (measured by hand, issue 9).
  double max_initial_mu = 0.0;
  // Stop when sum w (1 - w) over the GNC edges falls below this (weights are binary).
  double binary_tolerance = 1e-3;
  // The final solve keeps the kept GNC edges under a Cauchy kernel of this scale (sigmas;
  // 0 = plain least squares): TLS rejects the gross outliers, the kernel tempers the
  // remaining heavy tail of the radio model's errors.
  double final_cauchy_scale = 1.0;
  // Starts of the final solve. "both": from the GNC estimate and from the initial values (the
  // lower cost wins). "gnc": from the GNC estimate only, which halves the final cost; the cold
  // start must converge from far away. "both" by default: the cold start can win (it does on
  // the small world).
  std::string final_start = "both";
  // The first solve, whose residuals start the graduation, puts the GNC edges under a Cauchy
  // kernel of this scale (sigmas; 0 = least squares as in Yang et al.): a less distorted start
  // when the false closures are many.
  double initial_cauchy_scale = 0.0;
  // Where the re-weighting starts. "least_squares" (Yang et al.): a least-squares solve (or
  // under initial_cauchy_scale), then the graduation from mu_0. "initial": the graph's initial
  // estimate is trusted (e.g. the WiFi SLAM trajectory that seeds the fused WiFi+LTE graph):
  // the TLS decision at that estimate (mu -> infinity: kept when |r| <= c), taken once, then
  // the final solves; no least-squares solve lets the false closures of another family pull
  // the estimate first.
  // "auto": "initial" when rs-optimize is given --initial, else "least_squares".
  std::string start = "auto";
  // Graduated admission by similarity (start least_squares; 0 = off). Radio closures are
  // admitted in bands of this width, most similar first: GNC solves the band with the highest
  // similarity alone, then each lower band joins at the estimate of the bands above it, where
  // every closure admitted so far (the new band's and the earlier ones') is decided by TLS
  // (kept when |r| <= c) and the graph solved again. A false closure of a low band then meets
  // an estimate the true closures of the high bands have already corrected, not the
  // least-squares solution its like distort. GNC edges without a similarity (<= 0, e.g.
  // LiDAR loops) join with the first band; edges outside GNC are unaffected.
  double admission_step = 0.0;
  // Front-end consistency of the GNC edges, before the solve (issue 9): the sequence test of
  // radio/consistency.h (the one rs-radio-loops runs with radio_loops.consistency), applied by
  // rs-optimize to every distance constraint it loads, so that closures added after
  // rs-radio-loops (another family's, injected ones) pass through it too. method none = off
  // (the default): on with min_support 3 it meets the false-closure targets relative to its
  // clean run on the small and building worlds, but that clean building run is worse than the
  // defaults' (docs/results.md, false-closure study: its last columns).
  radio::ConsistencyOptions consistency;
  // What becomes of a GNC edge with fewer than consistency.min_support supporters:
  // "reject": weight 0, left out of every solve (a front-end rejection);
  // "admit": left out of the GNC solve; then decided once by TLS at its estimate (kept when
  // |r| <= c), as a lower band of graduated admission: a true closure the test could not
  // corroborate agrees with the estimate of the corroborated ones, a false one does not;
  // "warm_start": left out of the first solve only, whose estimate starts the graduation;
  // GNC then decides it like any other edge.
  std::string unsupported = "reject";
  // "admit": an unsupported edge is kept when its whitened residual at the estimate of the
  // supported ones is at most this (sigmas); 0 = the family's TLS threshold c.
  double admit_sigma = 0.0;

  void Visit(FieldVisitor& v);
  void Check() const;
};

// One family's outcome: closures with final weight >= 0.5 are kept, the others rejected.
struct RobustFamilyReport {
  std::string family;
  int num_kept = 0;
  int num_rejected = 0;
  int num_unsupported = 0;  // Edges the consistency test found without enough supporters.
};

struct RobustReport {
  std::vector<double> weights;  // Per graph edge (1 for families without "gnc").
  int outer_iterations = 0;     // Solves after the first (0: no GNC family in the graph).
  std::vector<RobustFamilyReport> families;  // GNC families only, sorted by name.
};

// TLS weight of a whitened residual r for threshold c (sigmas) at control parameter mu
// (Yang et al. 2020, Eq. 14): 1 inside mu/(mu+1) c^2, 0 beyond (mu+1)/mu c^2, in between
// c sqrt(mu (mu + 1)) / |r| - mu.
double TlsWeight(double r, double c, double mu);

// Initial control parameter mu_0 = c^2 / (2 r_max^2 - c^2) (Yang et al. 2020, Remark 5);
// 1e6 (the TLS cost itself) when 2 r_max^2 <= c^2.
double TlsInitialMu(double r_max, double c);

// Whitened residual norm |r| of one edge at the graph's current estimates.
double EdgeWhitenedNorm(const PoseGraph& graph, const GraphEdge& e, double epsilon_m);

// Per graph edge: the supporters of its constraint by the sequence consistency test
// (radio::CountSupport over all constraints of `files`, concatenated in the order of
// GraphEdge::constraint_index, against `odometry` with its sessions `segment_starts_s`); -1
// where the test does not apply (an edge without a constraint, not a distance constraint, an
// end outside the odometry) and everywhere for method "none".
std::vector<int> EdgeSupport(const PoseGraph& graph, const std::vector<ConstraintFile>& files,
                             const Trajectory& odometry, const radio::ConsistencyOptions& options,
                             const std::vector<double>& segment_starts_s = {});

// Solves the graph in place. Families whose LossSpec type is "gnc" (scale = TLS threshold c
// in sigmas) are re-weighted by GNC-TLS; the first solve is least squares on them (or
// under initial_cauchy_scale), or with gnc.start "initial" the TLS re-weighting starts at the
// graph's initial estimate ("auto" is taken as "least_squares" here; RunOptimize resolves it).
// With gnc.admission_step > 0 the GNC edges are admitted in similarity bands (see
// GncOptions). The final solve uses binarised weights (rejected edges weigh 0, kept ones 1 under
// final_cauchy_scale), from the GNC estimate and from the initial values; the lower cost
// wins. Without a GNC family this is one SolvePoseGraph. Iteration counts of the returned
// summary add up over all solves.
// similarity: per graph edge, the closure's similarity (used by admission_step; <= 0 = none;
// empty = none known, admission off). support: per graph edge, EdgeSupport (empty = none
// known): GNC edges with 0 <= support < gnc.consistency.min_support are treated as
// gnc.unsupported says; those the test did not judge (radio::kNotJudged) are left out of the
// GNC solve and decided once at its estimate (as "admit").
SolveSummary SolveRobust(PoseGraph& graph, const SolverOptions& options, const GncOptions& gnc,
                         RobustReport* report, const std::vector<double>& similarity = {},
                         const std::vector<int>& support = {});

}  // namespace rs
