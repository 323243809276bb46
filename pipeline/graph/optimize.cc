#include "pipeline/graph/optimize.h"

#include <algorithm>

#include "pipeline/core/error.h"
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
}

SolverOptions OptimizeOptions::Solver() const {
  SolverOptions s;
  s.max_iterations = max_iterations;
  s.function_tolerance = function_tolerance;
  s.gradient_tolerance = gradient_tolerance;
  s.parameter_tolerance = parameter_tolerance;
  s.num_threads = num_threads;
  s.distance_epsilon_m = distance_epsilon_m;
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
