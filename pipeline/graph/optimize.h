// The optimize stage's library entry (sections "optimize" and "optimize_lidar" of the config):
// odometry + constraint files -> pose graph -> Ceres -> trajectory at node times.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/graph/graph_builder.h"
#include "pipeline/graph/pose_graph.h"

namespace rs {

struct OptimizeOptions {
  GraphOptions graph;
  // Robust losses, "family:type[:scale]" with family = a constraint source ("odometry",
  // "wifi", "lte", "icp", "lidar-loop", ...) or "*" for any other; type none | huber | cauchy;
  // scale in standard deviations of the whitened residual. First match wins.
  std::vector<std::string> robust_losses = {"odometry:none", "icp:none", "*:cauchy:2"};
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
  // Constraint sources taken from the constraint files ("wifi", "icp", ...); empty = all.
  std::vector<std::string> sources;

  void Visit(FieldVisitor& v);
  void Check() const;
  SolverOptions Solver() const;
};

// Section "optimize_lidar": the second, Radio+LiDAR optimisation. Same keys; its defaults
// take the ICP chain (odometry only across its gaps) and the LiDAR loop closures. Radio
// constraints join when "wifi" / "lte" is added to `sources`.
struct OptimizeLidarOptions : OptimizeOptions {
  OptimizeLidarOptions() {
    graph.odometry_edges = "gaps";
    sources = {"icp", "icp-skip", "odometry-fallback", "lidar-loop"};
  }
};

struct OptimizeResult {
  PoseGraph initial_graph;  // As built, with initial estimates (for g2o export).
  PoseGraph solved_graph;   // The same graph with the optimized estimates.
  Trajectory trajectory;    // Optimized poses at node times.
  BuildInfo build;
  SolveSummary summary;
};

// Reads the odometry, every constraints file and the optional initial trajectory (empty path
// = none), builds and solves the graph.
OptimizeResult RunOptimize(const std::string& odometry_path,
                           const std::vector<std::string>& constraint_paths,
                           const std::string& initial_path, const OptimizeOptions& options);

// Solves a standard g2o file (ReadG2o): result.trajectory holds the vertex ids as times,
// result.initial_graph the graph as read. Robust losses apply only to entries naming the g2o
// families ("g2o", "g2o-distance"); "*" does not, so a benchmark's chi2 stays least squares.
OptimizeResult RunOptimizeG2o(const std::string& g2o_path, const OptimizeOptions& options);

// Solver summary, build counts and per-family residual statistics as a JSON object text
// (no wall-clock times, so outputs stay byte-identical).
std::string OptimizeSummaryJson(const OptimizeResult& result);

}  // namespace rs
