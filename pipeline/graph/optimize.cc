#include "pipeline/graph/optimize.h"

#include <algorithm>

#include "pipeline/core/error.h"
#include "pipeline/graph/g2o.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"

namespace rs {

void OptimizeOptions::Visit(FieldVisitor& v) {
  VisitGroup(v, "graph", "pose graph nodes and odometry edges", &graph);
  v.Field(
      "robust_losses", &robust_losses,
      "per family 'source:none|huber|cauchy[:scale]' ('*' = any other source); scale in sigmas");
  v.Field("distance_epsilon_m", &distance_epsilon_m,
          "distance residual uses sqrt(|d|^2 + eps^2) (m)");
  v.Field("max_iterations", &max_iterations, "Levenberg-Marquardt iterations");
  v.Field("function_tolerance", &function_tolerance, "stop at this relative cost decrease");
  v.Field("gradient_tolerance", &gradient_tolerance, "stop at this gradient max-norm");
  v.Field("parameter_tolerance", &parameter_tolerance, "stop at this relative step");
  v.Field("num_threads", &num_threads, "Ceres threads");
  v.Field("initialization", &initialization,
          "initial estimate: given | spanning_tree | orientation_first | auto (lower cost of "
          "given and orientation_first)");
  v.Field("trust_region", &trust_region, "first minimizer: levenberg_marquardt | dogleg");
  v.Field("fallback_iterations", &fallback_iterations,
          "iterations of the other minimizer when the first hits max_iterations; 0 = none");
  v.Field("sparse_backend", &sparse_backend, "sparse Cholesky: suite_sparse | eigen_sparse");
  v.Field("sources", &sources, "constraint sources used from the files; empty = all");
}

void OptimizeOptions::Check() const {
  graph.Check();
  for (const std::string& s : robust_losses) {
    LossSpec spec;
    Require(ParseLossSpec(s, &spec), "robust_losses",
            "entries are 'family:none', 'family:huber:scale' or 'family:cauchy:scale'");
  }
  Require(distance_epsilon_m > 0.0 && distance_epsilon_m < 1.0, "distance_epsilon_m",
          "must be in (0, 1) m");
  Require(max_iterations >= 1, "max_iterations", "must be >= 1");
  Require(function_tolerance > 0.0, "function_tolerance", "must be > 0");
  Require(gradient_tolerance > 0.0, "gradient_tolerance", "must be > 0");
  Require(parameter_tolerance > 0.0, "parameter_tolerance", "must be > 0");
  Require(num_threads >= 1 && num_threads <= 64, "num_threads", "must be in [1, 64]");
  Require(initialization == "given" || initialization == "spanning_tree" ||
              initialization == "orientation_first" || initialization == "auto",
          "initialization", "must be given, spanning_tree, orientation_first or auto");
  Require(trust_region == "levenberg_marquardt" || trust_region == "dogleg", "trust_region",
          "must be levenberg_marquardt or dogleg");
  Require(fallback_iterations >= 0, "fallback_iterations", "must be >= 0");
  Require(sparse_backend == "suite_sparse" || sparse_backend == "eigen_sparse", "sparse_backend",
          "must be suite_sparse or eigen_sparse");
}

SolverOptions OptimizeOptions::Solver() const {
  SolverOptions s;
  s.max_iterations = max_iterations;
  s.function_tolerance = function_tolerance;
  s.gradient_tolerance = gradient_tolerance;
  s.parameter_tolerance = parameter_tolerance;
  s.num_threads = num_threads;
  s.distance_epsilon_m = distance_epsilon_m;
  s.initialization = initialization;
  s.trust_region = trust_region;
  s.fallback_iterations = fallback_iterations;
  s.sparse_backend = sparse_backend;
  for (const std::string& text : robust_losses) {
    LossSpec spec;
    if (ParseLossSpec(text, &spec)) s.losses.push_back(spec);
  }
  return s;
}

OptimizeResult RunOptimize(const std::string& odometry_path,
                           const std::vector<std::string>& constraint_paths,
                           const std::string& initial_path, const OptimizeOptions& options) {
  std::vector<double> segment_starts_s;
  const Trajectory odometry = ReadTrajectoryJson(odometry_path, &segment_starts_s);
  std::vector<ConstraintFile> files;
  for (const std::string& p : constraint_paths) {
    std::vector<Constraint> constraints = ReadConstraintsJson(p);
    if (!options.sources.empty()) {
      std::vector<Constraint> kept;
      for (Constraint& c : constraints) {
        if (std::find(options.sources.begin(), options.sources.end(), c.source) !=
            options.sources.end()) {
          kept.push_back(std::move(c));
        }
      }
      constraints = std::move(kept);
    }
    files.push_back({p, std::move(constraints)});
  }
  Trajectory initial;
  if (!initial_path.empty()) initial = ReadTrajectoryJson(initial_path);
  if (!initial_path.empty() && initial.empty()) throw InputError(initial_path, 0, "poses: empty");

  OptimizeResult result;
  PoseGraph graph =
      BuildPoseGraph(odometry, odometry_path, files, initial_path.empty() ? nullptr : &initial,
                     options.graph, &result.build, segment_starts_s);
  result.initial_graph = graph;
  result.summary = SolvePoseGraph(graph, options.Solver());
  for (size_t k = 0; k < graph.times_s.size(); ++k) {
    result.trajectory.push_back({graph.times_s[k], graph.world_from_node[k]});
  }
  result.solved_graph = std::move(graph);
  return result;
}

OptimizeResult RunOptimizeG2o(const std::string& g2o_path, const OptimizeOptions& options) {
  OptimizeResult result;
  PoseGraph graph = ReadG2o(g2o_path);
  result.initial_graph = graph;
  SolverOptions solver = options.Solver();
  std::vector<LossSpec> named;
  for (const LossSpec& l : solver.losses) {
    if (l.family != "*") named.push_back(l);
  }
  solver.losses = named;
  result.summary = SolvePoseGraph(graph, solver);
  result.build.num_nodes = static_cast<int>(graph.world_from_node.size());
  for (const GraphEdge& e : graph.edges) {
    ++(e.type == GraphEdge::Type::kSe2 ? result.build.num_se2_edges
                                       : result.build.num_distance_edges);
  }
  for (size_t k = 0; k < graph.times_s.size(); ++k) {
    result.trajectory.push_back({graph.times_s[k], graph.world_from_node[k]});
  }
  result.solved_graph = std::move(graph);
  return result;
}

std::string OptimizeSummaryJson(const OptimizeResult& r) {
  const SolveSummary& s = r.summary;
  Json j;
  j["num_nodes"] = r.build.num_nodes;
  j["num_constraint_nodes"] = r.build.num_constraint_nodes;
  j["num_odometry_edges"] = r.build.num_odometry_edges;
  j["num_segment_gap_edges"] = r.build.num_segment_gap_edges;
  j["num_se2_edges"] = r.build.num_se2_edges;
  j["num_distance_edges"] = r.build.num_distance_edges;
  j["num_skipped_same_node"] = r.build.num_skipped_same_node;
  j["initial_cost"] = s.initial_cost;
  j["final_cost"] = s.final_cost;
  j["iterations"] = s.iterations;
  j["successful_iterations"] = s.successful_iterations;
  j["termination"] = s.termination;
  j["initialization"] = s.initialization;
  j["strategy"] = s.strategy;
  j["warnings"] = s.warnings;
  j["usable"] = s.usable;
  Json families = Json::object();
  for (const FamilyStats& f : s.families) {
    families[f.family] = {
        {"num_edges", f.num_edges},       {"initial_cost", f.initial_cost},
        {"final_cost", f.final_cost},     {"rms_whitened", f.rms_whitened},
        {"max_whitened", f.max_whitened}, {"rms_distance_error_m", f.rms_distance_error_m}};
  }
  j["families"] = std::move(families);
  return j.dump();
}

}  // namespace rs
