// The optimize stage's library entry (sections "optimize" and "optimize_lidar" of the config):
// odometry + constraints -> pose graph -> Ceres -> trajectory at node times. The stage main
// reads and writes the files.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/graph/graph_builder.h"
#include "pipeline/graph/pose_graph.h"
#include "pipeline/graph/robust.h"
#include "pipeline/graph/session_placement.h"

namespace rs {

struct OptimizeOptions {
  // The WiFi SLAM graph (section "optimize"): radio closure ends anchored to the odometry
  // nodes (GraphOptions::distance_ends), every 1 m: fewer nodes than a node per closure end,
  // so a faster solve at scale (make scale, docs/scale.md), with the sample worlds' and CARMEN
  // WiFi SLAM results unchanged within noise when chosen (issue 15, by hand). A coarser
  // spacing (configs/scale.yaml) is faster still but moved the split building's result when
  // tried, so it is not the default.
  OptimizeOptions() { graph.distance_ends = "anchored"; }
  GraphOptions graph;
  // Placement of the sessions of a multi-session campaign from their radio closures, the
  // initial guess of the joint solve (graph.session_link "none"; session_placement.h).
  SessionPlacementOptions placement;
  // Robust losses, "family:type[:scale]" with family = a constraint source ("odometry",
  // "wifi", "lte", "icp", "lidar-loop", ...) or "*" for any other; type none | huber | cauchy
  // | gnc (truncated least squares by graduated non-convexity, robust.h); scale in standard
  // deviations of the whitened residual (gnc: the truncation threshold). First match wins.
  // Default: GNC-TLS at 3 sigma on the radio closures (docs/results.md, false-closure study).
  std::vector<std::string> robust_losses = {"odometry:none", "icp:none", "wifi:gnc:3", "lte:gnc:3",
                                            "*:cauchy:2"};
  GncOptions gnc;  // outer loop of the "gnc" families
  // A warning is printed when more than warn_share of a constraint family's kept edges end
  // more than warn_sigma standard deviations (whitened residual) from the solution.
  double warn_sigma = 5.0;
  double warn_share = 0.1;
  double distance_epsilon_m = 1e-3;  // smoothing of ||p_i - p_j|| at 0 (m)
  int max_iterations = 100;
  double function_tolerance = 1e-6;   // relative cost change
  double gradient_tolerance = 1e-10;  // max norm of the projected gradient
  double parameter_tolerance = 1e-8;  // relative step size
  int num_threads = 1;                // Ceres threads (>1 may change the last bits; see docs)
  // Initial estimate: given | spanning_tree | orientation_first | auto (orientation-first
  // when its cost is lower than the given estimate's); see SolverOptions.
  std::string initialization = "auto";
  std::string trust_region = "levenberg_marquardt";  // first minimizer: or dogleg
  // Iterations of the other minimizer when the first stops at max_iterations (0 = none; the
  // default, see SolverOptions::fallback_iterations for the measurement).
  int fallback_iterations = 0;
  std::string sparse_backend = "suite_sparse";  // or eigen_sparse
  // Linear solver of the steps: sparse_cholesky | cgnr_chain (see SolverOptions).
  std::string linear_solver = "sparse_cholesky";
  // Constraint sources taken from the constraint files ("wifi", "icp", ...); empty = all.
  std::vector<std::string> sources;
  // Distance closures of these sources are taken in the within form: at most z apart, z =
  // their attribute model_quantile_m (rs-radio-loops records it for a model with quantiles),
  // no cost inside the bound (core/types.h DistanceForm). Empty = each closure as written.
  std::vector<std::string> within_sources;
  // Constraints whose attribute robust_weight is below 0.5 are left out: the rejections of an
  // earlier solve (its --out-closures file) carried over.
  bool drop_rejected = false;
  // Closures of these sources are left out where a kept distance closure of another source
  // already ties the same two places: both ends within tie_window_m of its ends along the
  // odometry path (graph/fused.h). Empty = off.
  std::vector<std::string> tied_sources;
  double tie_window_m = 3.0;  // path distance between the ends of a tie and of the tied (m)

  void Visit(FieldVisitor& v);
  void Check() const;
  SolverOptions Solver() const;
};

// Section "optimize_lidar": the second, Radio+LiDAR optimisation. Same keys; its defaults
// take the ICP chain (odometry only across its gaps) and the LiDAR loop closures. Radio
// constraints join when "wifi" / "lte" is added to `sources`.
struct OptimizeLidarOptions : OptimizeOptions {
  OptimizeLidarOptions() {
    graph.distance_ends = "nodes";  // GraphOptions' layout: a node per constraint end, 1 m.
    graph.node_spacing_m = 1.0;
    graph.odometry_edges = "gaps";
    sources = {"icp", "icp-skip", "odometry-fallback", "lidar-loop"};
  }
};

// Section "optimize_fused": the fused WiFi+LTE graph (issue 9), solved in a second stage
// from the WiFi SLAM trajectory (--initial) with the WiFi SLAM closures file (--constraints
// closures_wifi.json) and the LTE closures. The WiFi closures keep WiFi SLAM's decisions
// (drop_rejected) under the kernel of its final solve (cauchy 1 = gnc.final_cauchy_scale);
// the LTE closures are within bounds (within_sources), each decided once by TLS at the WiFi
// estimate (gnc.start initial) at 1 sigma. LTE fingerprints repeat across a floor (few,
// broad cells): as gaussian closures about mu(d|s) even the true ones push close poses
// apart and pull far ones to mu; as bounds they only pull in pairs the WiFi estimate puts
// beyond the bound. The sessions are not placed again (the WiFi trajectory is placed).
// Chosen on the building world and CARMEN intel; judged on small, aces, building-heldout and
// the split building (docs/results.md).
// An LTE closure is admitted only between places no kept WiFi closure ties (tied_sources
// lte, tie_window_m 3): where WiFi ties the places the bound adds only its one-sided pull
// (fused.h). Window chosen on building, building-heldout and the split building (3 m keeps
// building's gain, 10 m loses it); judged on small, CARMEN intel and aces, building-paper and
// the held-out split (docs/results.md, fused table). Not met: fused <= WiFi on
// building-heldout, both split worlds and the fused-* seed runs of the fused table.
struct OptimizeFusedOptions : OptimizeOptions {
  OptimizeFusedOptions() {
    tied_sources = {"lte"};
    graph.distance_ends = "nodes";  // The layout it was chosen with: a node per end, 1 m.
    graph.node_spacing_m = 1.0;
    robust_losses = {"odometry:none", "icp:none", "wifi:cauchy:1", "lte:gnc:1", "*:cauchy:2"};
    within_sources = {"lte"};
    drop_rejected = true;
    gnc.start = "initial";
    placement.enabled = false;
  }
};

// The sessions of a multi-session graph (empty `sessions` for one session).
struct SessionSummary {
  int index = 0;
  double start_s = 0.0;  // Time of its first odometry pose (0 = the odometry's start).
  int num_nodes = 0;
  // In component 0 of the session graph: the largest one when placement ran, else the one
  // holding session 0.
  bool placed = true;
  int component = 0;
  int parent = -1;         // Session it was registered against first (-1: seed or not placed).
  int num_closures = 0;    // Radio closures used to register it ...
  int num_inliers = 0;     // ... and their inliers.
  Se2 world_from_session;  // Placement applied to its odometry guess.
};

struct OptimizeResult {
  PoseGraph initial_graph;  // As built, with initial estimates (for g2o export).
  PoseGraph solved_graph;   // The same graph with the optimized estimates.
  Trajectory trajectory;    // Optimized poses at node times and odometry poses (densify.h).
  // The odometry's sessions on `trajectory` (SessionStartsOn): the starts after its first pose
  // and the names of the sessions it holds (empty for one unnamed session).
  std::vector<double> trajectory_session_starts_s;
  std::vector<std::string> trajectory_session_names;
  BuildInfo build;
  SolveSummary summary;
  RobustReport robust;  // GNC weights per edge of initial_graph and kept / rejected counts.
  std::vector<SessionSummary> sessions;
  bool sessions_placed = false;         // Placement ran.
  int num_cross_component_dropped = 0;  // Distance edges between unconnected components.
  int num_tied_dropped = 0;             // Closures left out as tied (tied_sources).
  // Per constraint family: kept edges ending more than warn_sigma from the solution.
  std::vector<std::pair<std::string, int>> num_over_warn_sigma;
  std::vector<std::string> warnings;  // Families over warn_share, as messages.
};

// Why the result must not be written as a success ("" = usable): Ceres reported an unusable
// solution or FAILURE, or a cost or pose is not finite.
std::string OptimizeFailure(const OptimizeResult& result);

// The input constraints of kept / rejected edges: every constraint that became a graph edge,
// in input order, with attributes "robust_weight" (final GNC weight, 1 without GNC) and
// "whitened_residual" appended. `constraints` are all files' constraints concatenated (the
// indices of GraphEdge::constraint_index).
std::vector<Constraint> ClosureDecisions(const OptimizeResult& result,
                                         const std::vector<Constraint>& constraints,
                                         double distance_epsilon_m);

// What the optimize stage reads: the odometry with its sessions, the constraint files and an
// optional initial trajectory. The sources (paths) are named in errors.
struct OptimizeInputs {
  Trajectory odometry;
  std::string odometry_source;
  std::vector<double> segment_starts_s;     // The odometry's sessions (ReadTrajectoryJson) ...
  std::vector<std::string> session_names;   // ... and their names (may be empty).
  std::vector<ConstraintFile> constraints;  // Every source, all of its constraints.
  std::optional<Trajectory> initial;        // The initial estimate; none = from the odometry.
  std::string initial_source;
};

// Keeps the constraints of options.sources (all when empty), builds and solves the graph.
// `used` (may be null) receives the constraints given to the graph, concatenated (the indices
// of GraphEdge::constraint_index, for ClosureDecisions).
OptimizeResult RunOptimize(const OptimizeInputs& inputs, const OptimizeOptions& options,
                           std::vector<Constraint>* used = nullptr);

// Solves a standard g2o graph (ReadG2o): result.trajectory holds the vertex ids as times,
// result.initial_graph the graph as given. Robust losses apply only to entries naming the g2o
// families ("g2o", "g2o-distance"); "*" does not, so a benchmark's chi2 stays least squares.
OptimizeResult RunOptimizeG2o(PoseGraph graph, const OptimizeOptions& options);

// Solver summary, build counts and per-family residual statistics as a JSON object text
// (no wall-clock times, so outputs stay byte-identical).
std::string OptimizeSummaryJson(const OptimizeResult& result);

}  // namespace rs
