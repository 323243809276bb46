#include "pipeline/graph/optimize.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "pipeline/core/error.h"
#include "pipeline/graph/densify.h"
#include "pipeline/graph/fused.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"

namespace rs {

void OptimizeOptions::Visit(FieldVisitor& v) {
  VisitGroup(v, "graph", "pose graph nodes and odometry edges", &graph);
  VisitGroup(v, "placement", "placement of the sessions from their radio closures", &placement);
  v.Field(
      "robust_losses", &robust_losses,
      "per family 'source:none|huber|cauchy[:scale]' ('*' = any other source); scale in sigmas");
  VisitGroup(v, "gnc", "graduated non-convexity of the 'gnc' families", &gnc);
  v.Field("warn_sigma", &warn_sigma,
          "warn when more than warn_share of a family's kept edges end beyond this many sigmas");
  v.Field("warn_share", &warn_share, "share of a family's kept edges (see warn_sigma)");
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
  v.Field("linear_solver", &linear_solver,
          "steps by sparse_cholesky (exact) | cgnr_chain (conjugate gradients preconditioned by "
          "the odometry chain's factor)");
  v.Field("sources", &sources, "constraint sources used from the files; empty = all");
  v.Field("within_sources", &within_sources,
          "distance closures of these sources become within bounds at their attribute "
          "model_quantile_m; empty = as written");
  v.Field("drop_rejected", &drop_rejected,
          "leave out constraints whose attribute robust_weight (an earlier solve's "
          "--out-closures) is below 0.5");
  v.Field("tied_sources", &tied_sources,
          "closures of these sources are left out where a kept closure of another source ties "
          "the same two places (ends within tie_window_m along the path); empty = off");
  v.Field("tie_window_m", &tie_window_m,
          "path distance between the ends of a tie and of the tied closure (m)");
}

void OptimizeOptions::Check() const {
  graph.Check();
  CheckGroup("placement", placement);
  for (const std::string& s : robust_losses) {
    LossSpec spec;
    Require(ParseLossSpec(s, &spec), "robust_losses",
            "entries are 'family:none' or 'family:huber|cauchy|gnc:scale'");
  }
  CheckGroup("gnc", gnc);
  Require(std::isfinite(warn_sigma) && warn_sigma > 0.0, "warn_sigma", "must be > 0");
  Require(warn_share >= 0.0 && warn_share <= 1.0, "warn_share", "must be in [0, 1]");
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
  Require(linear_solver == "sparse_cholesky" || linear_solver == "cgnr_chain", "linear_solver",
          "must be sparse_cholesky or cgnr_chain");
  Require(std::isfinite(tie_window_m) && tie_window_m > 0.0, "tie_window_m", "must be > 0 m");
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
  s.linear_solver = linear_solver;
  for (const std::string& text : robust_losses) {
    LossSpec spec;
    if (ParseLossSpec(text, &spec)) s.losses.push_back(spec);
  }
  return s;
}

namespace {

// Counts, per constraint family, the kept edges beyond warn_sigma and words a warning for
// each family over warn_share.
void CheckResiduals(const PoseGraph& solved, double epsilon_m, const OptimizeOptions& options,
                    OptimizeResult* result) {
  std::map<std::string, std::pair<int, int>> counts;  // family -> (kept, over)
  for (size_t k = 0; k < solved.edges.size(); ++k) {
    const GraphEdge& e = solved.edges[k];
    if (e.constraint_index < 0 || e.weight <= 0.0) continue;
    auto& c = counts[e.family];
    ++c.first;
    if (EdgeWhitenedNorm(solved, e, epsilon_m) > options.warn_sigma) ++c.second;
  }
  for (const auto& [family, c] : counts) {
    result->num_over_warn_sigma.emplace_back(family, c.second);
    if (c.second > options.warn_share * c.first) {
      char msg[256];
      std::snprintf(msg, sizeof(msg),
                    "%s: %d of %d kept constraints end more than %.1f sigma from the solution "
                    "(false closures?)",
                    family.c_str(), c.second, c.first, options.warn_sigma);
      result->warnings.push_back(msg);
    }
  }
}

// The graph's estimates as a trajectory at node times.
Trajectory NodeTrajectory(const PoseGraph& graph) {
  Trajectory trajectory;
  for (size_t k = 0; k < graph.times_s.size(); ++k) {
    trajectory.push_back({graph.times_s[k], graph.world_from_node[k]});
  }
  return trajectory;
}

// Per constraint (all files, in order) its "similarity" attribute; 0 without one.
std::vector<double> EdgeSimilarity(const PoseGraph& graph,
                                   const std::vector<ConstraintFile>& files) {
  std::vector<double> by_constraint;
  for (const ConstraintFile& f : files) {
    for (const Constraint& c : f.constraints) {
      double s = 0.0;
      for (const auto& [key, value] : c.attributes) {
        if (key == "similarity") s = value;
      }
      by_constraint.push_back(s);
    }
  }
  std::vector<double> out;
  for (const GraphEdge& e : graph.edges) {
    out.push_back(e.constraint_index >= 0 ? by_constraint[e.constraint_index] : 0.0);
  }
  return out;
}

// Sessions of the graph, with the placement when it ran; a warning names the unplaced ones.
void SummarizeSessions(const PoseGraph& graph, const std::vector<double>& starts_s,
                       const SessionPlacement* p, OptimizeResult* result) {
  const int n = static_cast<int>(starts_s.size()) + 1;
  if (n < 2) return;
  std::vector<int> component = SessionComponents(graph, n);
  std::vector<int> session_component(n, -1);
  result->sessions.resize(n);
  for (size_t k = 0; k < graph.session.size(); ++k) {
    ++result->sessions[graph.session[k]].num_nodes;
    session_component[graph.session[k]] = component[k];
  }
  std::string unplaced;
  for (int s = 0; s < n; ++s) {
    SessionSummary& out = result->sessions[s];
    out.index = s;
    out.start_s = s == 0 ? 0.0 : starts_s[s - 1];
    out.component = p ? p->component[s] : session_component[s];
    out.placed = out.component == 0 && out.num_nodes > 0;
    if (p) {
      out.parent = p->parent[s];
      out.num_closures = p->num_closures[s];
      out.num_inliers = p->num_inliers[s];
      out.world_from_session = p->world_from_session[s];
    }
    if (!out.placed) unplaced += (unplaced.empty() ? "" : ", ") + std::to_string(s);
  }
  if (!unplaced.empty()) {
    result->warnings.push_back("sessions " + unplaced + " (of " + std::to_string(n) +
                               ") have no tie to " +
                               (p ? "the largest component" : "session 0's component") +
                               ": kept at their odometry guess, placed: false");
  }
}

}  // namespace

namespace {

bool Listed(const std::vector<std::string>& list, const std::string& name) {
  return std::find(list.begin(), list.end(), name) != list.end();
}

// A distance closure of a within source as the within bound at its model_quantile_m.
Constraint AsWithin(Constraint c, const std::string& path, size_t index) {
  if (c.type != Constraint::Type::kDistance || c.form == DistanceForm::kWithin) return c;
  const double* z = FindAttribute(c, "model_quantile_m");
  if (z == nullptr || !std::isfinite(*z) || *z < 0.0) {
    throw InputError(path, 0,
                     "constraints[" + std::to_string(index) +
                         "].attributes.model_quantile_m: missing or invalid (optimize "
                         "within_sources lists '" +
                         c.source + "'; rerun rs-radio-loops with a model retrained by rs-train)");
  }
  c.form = DistanceForm::kWithin;
  c.distance_m = *z;
  return c;
}

// The constraints of `sources` (all when empty), file by file, without the rejected ones
// (drop_rejected) and with the closures of within_sources as within bounds.
std::vector<ConstraintFile> KeepSources(const std::vector<ConstraintFile>& files,
                                        const OptimizeOptions& options) {
  std::vector<ConstraintFile> kept;
  for (const ConstraintFile& f : files) {
    kept.push_back({f.path, {}});
    for (size_t k = 0; k < f.constraints.size(); ++k) {
      const Constraint& c = f.constraints[k];
      if (!options.sources.empty() && !Listed(options.sources, c.source)) continue;
      if (options.drop_rejected && RejectedBySolve(c)) continue;
      kept.back().constraints.push_back(
          Listed(options.within_sources, c.source) ? AsWithin(c, f.path, k) : c);
    }
  }
  return kept;
}

}  // namespace

OptimizeResult RunOptimize(const OptimizeInputs& inputs, const OptimizeOptions& options,
                           std::vector<Constraint>* used) {
  OptimizeResult result;
  const std::vector<ConstraintFile> files = DropTiedClosures(
      KeepSources(inputs.constraints, options), inputs.odometry, inputs.segment_starts_s,
      options.tied_sources, options.tie_window_m, &result.num_tied_dropped);
  if (used != nullptr) {
    for (const ConstraintFile& f : files) {
      used->insert(used->end(), f.constraints.begin(), f.constraints.end());
    }
  }
  const bool given = inputs.initial.has_value();
  if (given && inputs.initial->empty()) throw InputError(inputs.initial_source, 0, "poses: empty");
  const std::vector<double>& segment_starts_s = inputs.segment_starts_s;
  PoseGraph graph = BuildPoseGraph(inputs.odometry, inputs.odometry_source, files,
                                   given ? &*inputs.initial : nullptr, options.graph, &result.build,
                                   segment_starts_s);
  SessionPlacement placement;
  const bool place = options.graph.session_link == "none" && options.placement.enabled &&
                     result.build.num_sessions > 1;
  if (place) {
    placement = PlaceGraphSessions(graph, result.build.num_sessions, EdgeSimilarity(graph, files),
                                   options.placement, &result.num_cross_component_dropped);
    result.sessions_placed = true;
  }
  SummarizeSessions(graph, segment_starts_s, place ? &placement : nullptr, &result);
  result.initial_graph = graph;
  const SolverOptions solver = options.Solver();
  GncOptions gnc = options.gnc;
  if (gnc.start == "auto") gnc.start = given ? "initial" : "least_squares";
  result.summary =
      SolveRobust(graph, solver, gnc, &result.robust, EdgeSimilarity(graph, files),
                  EdgeSupport(graph, files, inputs.odometry, gnc.consistency, segment_starts_s));
  result.trajectory = DensifyByOdometry(NodeTrajectory(graph), inputs.odometry, segment_starts_s);
  result.trajectory_session_starts_s = SessionStartsOn(
      result.trajectory, segment_starts_s, inputs.session_names, &result.trajectory_session_names);
  CheckResiduals(graph, solver.distance_epsilon_m, options, &result);
  result.solved_graph = std::move(graph);
  return result;
}

OptimizeResult RunOptimizeG2o(PoseGraph graph, const OptimizeOptions& options) {
  OptimizeResult result;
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
  result.trajectory = NodeTrajectory(graph);
  result.solved_graph = std::move(graph);
  return result;
}

std::string OptimizeFailure(const OptimizeResult& r) {
  const SolveSummary& s = r.summary;
  if (!s.usable || s.termination == "FAILURE") {
    return "Ceres returned no usable solution (termination " + s.termination + ")";
  }
  if (!std::isfinite(s.initial_cost) || !std::isfinite(s.final_cost)) {
    return "cost is not finite (initial " + std::to_string(s.initial_cost) + ", final " +
           std::to_string(s.final_cost) + ")";
  }
  for (const StampedPose& p : r.trajectory) {
    const Se2& x = p.world_from_robot;
    if (!std::isfinite(x.x()) || !std::isfinite(x.y()) || !std::isfinite(x.theta())) {
      return "pose at t = " + std::to_string(p.t_s) + " s is not finite";
    }
  }
  return "";
}

std::vector<Constraint> ClosureDecisions(const OptimizeResult& r,
                                         const std::vector<Constraint>& constraints,
                                         double distance_epsilon_m) {
  // The solved graph: the initial graph's edges at the optimized node poses (not the densified
  // trajectory's, which has a pose per odometry pose, not per node).
  PoseGraph solved = r.initial_graph;
  if (r.solved_graph.world_from_node.size() != solved.world_from_node.size()) {
    throw std::logic_error("ClosureDecisions: the solved graph has " +
                           std::to_string(r.solved_graph.world_from_node.size()) +
                           " nodes, the initial graph " +
                           std::to_string(solved.world_from_node.size()));
  }
  solved.world_from_node = r.solved_graph.world_from_node;
  std::vector<Constraint> out;
  for (size_t k = 0; k < solved.edges.size(); ++k) {
    const GraphEdge& e = solved.edges[k];
    if (e.constraint_index < 0 || e.constraint_index >= static_cast<int>(constraints.size())) {
      continue;
    }
    Constraint c = constraints[e.constraint_index];
    // An input that is itself a closures file (optimize_fused) gets this solve's values.
    c.attributes.erase(std::remove_if(c.attributes.begin(), c.attributes.end(),
                                      [](const std::pair<std::string, double>& a) {
                                        return a.first == "robust_weight" ||
                                               a.first == "whitened_residual";
                                      }),
                       c.attributes.end());
    const double w = k < r.robust.weights.size() ? r.robust.weights[k] : 1.0;
    c.attributes.emplace_back("robust_weight", w);
    c.attributes.emplace_back("whitened_residual", EdgeWhitenedNorm(solved, e, distance_epsilon_m));
    out.push_back(std::move(c));
  }
  return out;
}

namespace {

// Sessions block of the summary: counts, the unplaced indices and one entry per session.
Json SessionsJson(const OptimizeResult& r) {
  Json per = Json::array(), unplaced = Json::array();
  int num_placed = 0, num_components = 0;
  for (const SessionSummary& s : r.sessions) {
    num_placed += s.placed;
    num_components = std::max(num_components, s.component + 1);
    if (!s.placed) unplaced.push_back(s.index);
    const Se2& t = s.world_from_session;
    per.push_back({{"index", s.index},
                   {"start_s", s.start_s},
                   {"num_nodes", s.num_nodes},
                   {"placed", s.placed},
                   {"component", s.component},
                   {"parent", s.parent},
                   {"num_closures", s.num_closures},
                   {"num_inliers", s.num_inliers},
                   {"world_from_session", {t.x(), t.y(), t.theta()}}});
  }
  return {{"num_sessions", r.sessions.size()},
          {"placement", r.sessions_placed},
          {"num_placed", num_placed},
          {"num_components", num_components},
          {"num_cross_component_dropped", r.num_cross_component_dropped},
          {"unplaced", unplaced},
          {"per_session", per}};
}

}  // namespace

std::string OptimizeSummaryJson(const OptimizeResult& r) {
  const SolveSummary& s = r.summary;
  Json j;
  j["num_nodes"] = r.build.num_nodes;
  j["num_constraint_nodes"] = r.build.num_constraint_nodes;
  j["num_anchored_ends"] = r.build.num_anchored_ends;
  j["num_odometry_edges"] = r.build.num_odometry_edges;
  j["num_segment_gap_edges"] = r.build.num_segment_gap_edges;
  j["num_se2_edges"] = r.build.num_se2_edges;
  j["num_distance_edges"] = r.build.num_distance_edges;
  j["num_skipped_same_node"] = r.build.num_skipped_same_node;
  j["num_tied_dropped"] = r.num_tied_dropped;
  if (!r.sessions.empty()) j["sessions"] = SessionsJson(r);
  j["initial_cost"] = s.initial_cost;
  j["final_cost"] = s.final_cost;
  j["iterations"] = s.iterations;
  j["successful_iterations"] = s.successful_iterations;
  j["termination"] = s.termination;
  j["initialization"] = s.initialization;
  j["strategy"] = s.strategy;
  j["usable"] = s.usable;
  Json families = Json::object();
  for (const FamilyStats& f : s.families) {
    families[f.family] = {
        {"num_edges", f.num_edges},       {"initial_cost", f.initial_cost},
        {"final_cost", f.final_cost},     {"rms_whitened", f.rms_whitened},
        {"max_whitened", f.max_whitened}, {"rms_distance_error_m", f.rms_distance_error_m}};
  }
  j["families"] = std::move(families);
  Json robust = Json::object();
  for (const RobustFamilyReport& f : r.robust.families) {
    robust[f.family] = {{"num_kept", f.num_kept},
                        {"num_rejected", f.num_rejected},
                        {"num_unsupported", f.num_unsupported}};
  }
  j["gnc_outer_iterations"] = r.robust.outer_iterations;
  j["gnc"] = std::move(robust);
  Json over = Json::object();
  for (const auto& [family, n] : r.num_over_warn_sigma) over[family] = n;
  j["num_kept_over_warn_sigma"] = std::move(over);
  // The solver's warnings (e.g. NO_CONVERGENCE), then the residual checks' (CheckResiduals).
  std::vector<std::string> warnings = s.warnings;
  warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  j["warnings"] = warnings;
  return j.dump();
}

}  // namespace rs
