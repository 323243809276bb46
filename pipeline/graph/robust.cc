#include "pipeline/graph/robust.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace rs {
namespace {

// Adds the iteration counts of a later solve to the running summary.
void Accumulate(SolveSummary* total, const SolveSummary& s) {
  const double initial = total->initial_cost;
  const int iterations = total->iterations + s.iterations;
  const int successful = total->successful_iterations + s.successful_iterations;
  const double time_s = total->solve_time_s + s.solve_time_s;
  *total = s;
  total->initial_cost = initial;
  total->iterations = iterations;
  total->successful_iterations = successful;
  total->solve_time_s = time_s;
}

// `options` with the GNC families (threshold > 0) under a Cauchy kernel of `scale` sigmas
// (unchanged for scale 0).
SolverOptions WithCauchy(const SolverOptions& options, const PoseGraph& graph,
                         const std::vector<double>& threshold, double scale) {
  if (scale <= 0.0) return options;
  std::vector<LossSpec> losses;
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    const std::string& f = graph.edges[k].family;
    const bool listed =
        std::any_of(losses.begin(), losses.end(), [&](const LossSpec& l) { return l.family == f; });
    if (threshold[k] > 0.0 && !listed) losses.push_back({f, "cauchy", scale});
  }
  SolverOptions out = options;
  out.losses = losses;
  out.losses.insert(out.losses.end(), options.losses.begin(), options.losses.end());
  return out;
}

// gnc.start "initial": the TLS decision at the initial estimate, once (kept when |r| <= c).
// Re-deciding after each solve lets the kept false closures pull the estimate and admit
// more, which is what happens where most closures of a family are false (LTE on CARMEN aces:
// the fused rows of docs/results.md use this start).
void DecideAtInitial(PoseGraph& graph, const std::vector<double>& threshold, double epsilon_m) {
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    GraphEdge& e = graph.edges[k];
    if (threshold[k] > 0.0) e.weight = EdgeWhitenedNorm(graph, e, epsilon_m) <= threshold[k];
  }
}

}  // namespace

void GncOptions::Visit(FieldVisitor& v) {
  v.Field("mu_step", &mu_step, "GNC control parameter growth per outer iteration (> 1)");
  v.Field("max_outer_iterations", &max_outer_iterations, "bound on GNC re-weighting steps");
  v.Field("max_inner_iterations", &max_inner_iterations,
          "minimizer iterations per re-weighting step; 0 = max_iterations");
  v.Field("max_first_iterations", &max_first_iterations,
          "minimizer iterations of the first (least-squares) solve; 0 = max_iterations");
  v.Field("max_initial_mu", &max_initial_mu,
          "upper bound on GNC's initial control parameter mu_0; 0 = none (Yang et al.)");
  v.Field("binary_tolerance", &binary_tolerance,
          "stop when sum w (1 - w) over the GNC edges is below this");
  v.Field("initial_cauchy_scale", &initial_cauchy_scale,
          "Cauchy kernel (sigmas) of the GNC edges in the first solve; 0 = least squares");
  v.Field("final_cauchy_scale", &final_cauchy_scale,
          "Cauchy kernel (sigmas) of the kept GNC edges in the final solve; 0 = none");
  v.Field("final_start", &final_start,
          "final solve from both (GNC estimate and initial values, lower cost wins) | gnc (the "
          "GNC estimate only)");
  v.Field("admission_step", &admission_step,
          "admit radio closures in similarity bands this wide, most similar first (start "
          "least_squares); 0 = all at once");
  v.Field("start", &start,
          "least_squares (Yang et al.) | initial (TLS decision at the initial estimate, once) "
          "| auto (initial with --initial)");
  VisitGroup(v, "consistency",
             "sequence consistency test of the loaded GNC closures before the solve "
             "(radio_loops.consistency's test)",
             &consistency);
  v.Field("admit_sigma", &admit_sigma,
          "unsupported admit: kept when the whitened residual is at most this (sigmas); 0 = the "
          "family's TLS threshold");
  v.Field("unsupported", &unsupported,
          "GNC edges failing the consistency test: reject (left out) | admit (decided once by "
          "TLS at the estimate of the others) | warm_start (left out of the first solve only)");
}

void GncOptions::Check() const {
  Require(std::isfinite(mu_step) && mu_step > 1.0 && mu_step <= 100.0, "mu_step",
          "must be in (1, 100]");
  Require(max_outer_iterations >= 1 && max_outer_iterations <= 1000, "max_outer_iterations",
          "must be in [1, 1000]");
  Require(max_inner_iterations >= 0, "max_inner_iterations", "must be >= 0");
  Require(max_first_iterations >= 0, "max_first_iterations", "must be >= 0");
  Require(final_start == "both" || final_start == "gnc", "final_start", "must be both or gnc");
  Require(std::isfinite(initial_cauchy_scale) && initial_cauchy_scale >= 0.0,
          "initial_cauchy_scale", "must be >= 0");
  Require(std::isfinite(final_cauchy_scale) && final_cauchy_scale >= 0.0, "final_cauchy_scale",
          "must be >= 0");
  Require(std::isfinite(max_initial_mu) && max_initial_mu >= 0.0, "max_initial_mu", "must be >= 0");
  Require(std::isfinite(binary_tolerance) && binary_tolerance > 0.0, "binary_tolerance",
          "must be > 0");
  Require(admission_step == 0.0 || (admission_step >= 0.01 && admission_step <= 1.0),
          "admission_step", "must be 0 or in [0.01, 1]");
  Require(start == "least_squares" || start == "initial" || start == "auto", "start",
          "must be least_squares, initial or auto");
  CheckGroup("consistency", consistency);
  Require(std::isfinite(admit_sigma) && admit_sigma >= 0.0, "admit_sigma", "must be >= 0");
  Require(unsupported == "reject" || unsupported == "admit" || unsupported == "warm_start",
          "unsupported", "must be reject, admit or warm_start");
}

std::vector<int> EdgeSupport(const PoseGraph& graph, const std::vector<ConstraintFile>& files,
                             const Trajectory& odometry, const radio::ConsistencyOptions& options,
                             const std::vector<double>& segment_starts_s) {
  std::vector<int> out(graph.edges.size(), -1);
  if (options.method == "none") return out;
  std::vector<Constraint> all;
  for (const ConstraintFile& f : files)
    all.insert(all.end(), f.constraints.begin(), f.constraints.end());
  const std::vector<int> by_constraint =
      radio::CountSupport(all, odometry, options, nullptr, segment_starts_s);
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    const int c = graph.edges[k].constraint_index;
    if (c >= 0 && c < static_cast<int>(by_constraint.size())) out[k] = by_constraint[c];
  }
  return out;
}

double EdgeWhitenedNorm(const PoseGraph& graph, const GraphEdge& e, double epsilon_m) {
  const Se2& a = graph.world_from_node[e.i];
  const Se2& b = graph.world_from_node[e.j];
  if (e.type == GraphEdge::Type::kSe2) return Se2Residual(a, b, e.i_from_j, e.information).norm();
  return std::abs(DistanceEdgeResidual(a, b, e, epsilon_m));
}

double TlsWeight(double r, double c, double mu) {
  const double r2 = r * r, c2 = c * c;
  if (r2 <= mu / (mu + 1.0) * c2) return 1.0;
  if (r2 >= (mu + 1.0) / mu * c2) return 0.0;
  return c * std::sqrt(mu * (mu + 1.0)) / std::abs(r) - mu;
}

double TlsInitialMu(double r_max, double c) {
  const double denominator = 2.0 * r_max * r_max - c * c;
  // r_max^2 <= c^2 / 2: every residual already lies in the quadratic part at any mu >= 1.
  if (denominator <= 0.0) return 1e6;
  return std::max(c * c / denominator, 1e-6);
}

namespace {

// Similarity levels of graduated admission: 1 - step, 1 - 2 step, ... from the highest that
// admits a GNC edge down to the first that admits them all; empty when admission is off.
std::vector<double> AdmissionLevels(const std::vector<double>& threshold,
                                    const std::vector<double>& similarity, double step) {
  if (step <= 0.0 || similarity.size() != threshold.size()) return {};
  double lo = 2.0, hi = -1.0;
  for (size_t k = 0; k < threshold.size(); ++k) {
    if (threshold[k] <= 0.0 || similarity[k] <= 0.0) continue;  // No similarity: first band.
    lo = std::min(lo, similarity[k]);
    hi = std::max(hi, similarity[k]);
  }
  std::vector<double> levels;
  if (hi < lo) return levels;
  for (int n = 1;; ++n) {
    const double level = 1.0 - n * step;
    if (level > hi) continue;
    levels.push_back(level);
    if (level <= lo) break;
  }
  return levels;
}

// The options of a GNC re-weighting step: warm-started from the current estimate (no new
// initial guess), at most gnc.max_inner_iterations minimizer iterations when that is set.
SolverOptions ReweightingOptions(const SolverOptions& options, const GncOptions& gnc) {
  SolverOptions warm = options;
  warm.initialization = "given";
  if (gnc.max_inner_iterations > 0) warm.max_iterations = gnc.max_inner_iterations;
  return warm;
}

// The options of the first solve: least squares on the GNC edges (Yang et al.) or, with
// initial_cauchy_scale, a Cauchy kernel; at most gnc.max_first_iterations when that is set.
SolverOptions FirstSolveOptions(const SolverOptions& options, const GncOptions& gnc,
                                const PoseGraph& graph, const std::vector<double>& threshold) {
  SolverOptions first = WithCauchy(options, graph, threshold, gnc.initial_cauchy_scale);
  if (gnc.max_first_iterations > 0) first.max_iterations = gnc.max_first_iterations;
  return first;
}

// Least-squares (or Cauchy) solve, then the GNC-TLS graduation over the edges with
// threshold > 0 (Yang et al. 2020); the other edges keep their weights.
void Graduate(PoseGraph& graph, const SolverOptions& options, const GncOptions& gnc,
              const std::vector<double>& threshold, SolveSummary* total, RobustReport* local) {
  const SolverOptions warm = ReweightingOptions(options, gnc);
  *total = SolvePoseGraph(graph, FirstSolveOptions(options, gnc, graph, threshold));
  if (!total->usable) return;
  // mu_0 from the largest GNC residual of the least-squares solution.
  double mu = 1e6;
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    if (threshold[k] <= 0.0) continue;
    const double r = EdgeWhitenedNorm(graph, graph.edges[k], options.distance_epsilon_m);
    mu = std::min(mu, TlsInitialMu(r, threshold[k]));
  }
  if (gnc.max_initial_mu > 0.0) mu = std::min(mu, gnc.max_initial_mu);
  for (int it = 0; it < gnc.max_outer_iterations; ++it) {
    double non_binary = 0.0;
    for (size_t k = 0; k < graph.edges.size(); ++k) {
      if (threshold[k] <= 0.0) continue;
      const double r = EdgeWhitenedNorm(graph, graph.edges[k], options.distance_epsilon_m);
      const double w = TlsWeight(r, threshold[k], mu);
      graph.edges[k].weight = w;
      non_binary += w * (1.0 - w);
    }
    Accumulate(total, SolvePoseGraph(graph, warm));
    ++local->outer_iterations;
    if (!total->usable) return;
    if (non_binary < gnc.binary_tolerance) return;
    mu *= gnc.mu_step;
  }
}

// Final solve on binarised weights (kept edges count fully, rejected ones not at all), with the
// kept GNC edges under final_cauchy_scale, from the GNC estimate and (final_start "both") from
// the initial values: both minimise the same inlier problem, the lower cost wins.
void FinalSolve(PoseGraph& graph, const SolverOptions& options, const GncOptions& gnc,
                const std::vector<double>& threshold, const std::vector<Se2>& initial,
                SolveSummary* total, RobustReport* local) {
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    if (threshold[k] > 0.0) graph.edges[k].weight = graph.edges[k].weight >= 0.5 ? 1.0 : 0.0;
  }
  const SolverOptions final_options = WithCauchy(options, graph, threshold, gnc.final_cauchy_scale);
  SolverOptions warm_final = final_options;
  warm_final.initialization = "given";
  const SolveSummary warm_summary = SolvePoseGraph(graph, warm_final);
  local->outer_iterations += 1;
  Accumulate(total, warm_summary);
  if (gnc.final_start == "both") {
    PoseGraph cold = graph;
    cold.world_from_node = initial;
    const SolveSummary cold_summary = SolvePoseGraph(cold, final_options);
    local->outer_iterations += 1;
    Accumulate(total, cold_summary);
    if (cold_summary.usable && cold_summary.final_cost < warm_summary.final_cost) {
      graph.world_from_node = cold.world_from_node;
      total->final_cost = cold_summary.final_cost;
      total->families = cold_summary.families;
      total->usable = true;
      total->termination = cold_summary.termination;
      total->warnings = cold_summary.warnings;
      return;
    }
  }
  total->usable = warm_summary.usable;
  total->termination = warm_summary.termination;
  total->final_cost = warm_summary.final_cost;
  total->families = warm_summary.families;
  total->warnings = warm_summary.warnings;  // The taken solve's, not the cold one's.
}

}  // namespace

namespace {

// Per edge its TLS threshold (sigmas) from its family's "gnc" loss; 0 = not a GNC edge. Every
// edge's weight is reset to 1.
std::vector<double> GncThresholds(PoseGraph& graph, const SolverOptions& options) {
  std::vector<double> threshold(graph.edges.size(), 0.0);
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    const LossSpec* spec = FindLoss(options.losses, graph.edges[k].family);
    if (spec != nullptr && spec->type == "gnc") threshold[k] = spec->scale;
    graph.edges[k].weight = 1.0;
  }
  return threshold;
}

// GNC edges whose consistency support equals `wanted` (radio::kNotJudged: a run cut short by
// the path's start or end) or, for wanted = kUnsupported, lies in [0, min_support).
constexpr int kUnsupported = -100;
std::vector<bool> EdgesWithSupport(const std::vector<double>& threshold,
                                   const std::vector<int>& support, const GncOptions& gnc,
                                   int wanted) {
  std::vector<bool> out(threshold.size(), false);
  if (gnc.consistency.method == "none" || support.size() != threshold.size()) return out;
  for (size_t k = 0; k < threshold.size(); ++k) {
    const int n = support[k];
    const bool match =
        wanted == kUnsupported ? n >= 0 && n < gnc.consistency.min_support : n == wanted;
    out[k] = threshold[k] > 0.0 && match;
  }
  return out;
}

// Graduated admission (see GncOptions::admission_step): GNC on the first band alone (the
// others weigh 0), then each lower band joins, and every edge admitted so far is decided again
// at the current estimate.
void SolveByAdmission(PoseGraph& graph, const SolverOptions& options, const GncOptions& gnc,
                      const std::vector<double>& threshold, const std::vector<double>& similarity,
                      const std::vector<double>& levels, SolveSummary* total, RobustReport* local) {
  const SolverOptions warm = ReweightingOptions(options, gnc);
  const auto admitted = [&](size_t k, double level) {
    return threshold[k] > 0.0 && (similarity[k] <= 0.0 || similarity[k] >= level - 1e-12);
  };
  std::vector<double> first(threshold.size(), 0.0);
  for (size_t k = 0; k < threshold.size(); ++k) {
    if (admitted(k, levels.front())) first[k] = threshold[k];
    if (threshold[k] > 0.0 && first[k] <= 0.0) graph.edges[k].weight = 0.0;
  }
  Graduate(graph, options, gnc, first, total, local);
  for (size_t n = 1; n < levels.size() && total->usable; ++n) {
    for (size_t k = 0; k < threshold.size(); ++k) {
      if (!admitted(k, levels[n])) continue;
      graph.edges[k].weight =
          EdgeWhitenedNorm(graph, graph.edges[k], options.distance_epsilon_m) <= threshold[k];
    }
    Accumulate(total, SolvePoseGraph(graph, warm));
    ++local->outer_iterations;
  }
}

// gnc.unsupported "admit": each edge the consistency test left out is decided once by TLS at
// the estimate of the supported ones (kept when |r| <= admit_sigma, or c when 0) and becomes a GNC
// edge of the final solve again.
void AdmitAtEstimate(PoseGraph& graph, const std::vector<double>& gnc_threshold,
                     const std::vector<bool>& admit, double admit_sigma, double epsilon_m,
                     std::vector<double>* threshold) {
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    if (!admit[k]) continue;
    (*threshold)[k] = gnc_threshold[k];
    const double gate = admit_sigma > 0.0 ? admit_sigma : gnc_threshold[k];
    graph.edges[k].weight = EdgeWhitenedNorm(graph, graph.edges[k], epsilon_m) <= gate;
  }
}

// Weights per edge and kept / rejected counts per GNC family (gnc_edge: the family's loss is
// "gnc", whether or not the consistency test left the edge out).
void FillReport(const PoseGraph& graph, const std::vector<bool>& gnc_edge,
                const std::vector<bool>& unsupported, RobustReport* local) {
  std::map<std::string, RobustFamilyReport> families;
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    const GraphEdge& e = graph.edges[k];
    local->weights.push_back(e.weight);
    if (!gnc_edge[k]) continue;
    RobustFamilyReport& f = families[e.family];
    f.family = e.family;
    (e.weight >= 0.5 ? f.num_kept : f.num_rejected) += 1;
    f.num_unsupported += unsupported[k];
  }
  for (auto& kv : families) local->families.push_back(kv.second);
}

}  // namespace

SolveSummary SolveRobust(PoseGraph& graph, const SolverOptions& options, const GncOptions& gnc,
                         RobustReport* report, const std::vector<double>& similarity,
                         const std::vector<int>& support) {
  // Threshold per edge (sigmas); 0 = not a GNC edge (or one the front-end rejected).
  std::vector<double> threshold = GncThresholds(graph, options);
  std::vector<bool> gnc_edge(threshold.size());
  for (size_t k = 0; k < threshold.size(); ++k) gnc_edge[k] = threshold[k] > 0.0;
  const std::vector<bool> unsupported = EdgesWithSupport(threshold, support, gnc, kUnsupported);
  const std::vector<bool> unjudged = EdgesWithSupport(threshold, support, gnc, radio::kNotJudged);
  // Decided once at the estimate of the others: the unjudged edges, and with "admit" the
  // unsupported ones.
  std::vector<bool> admit(threshold.size(), false);
  const std::vector<double> gnc_threshold = threshold;
  for (size_t k = 0; k < threshold.size(); ++k) {
    if (!unsupported[k] && !unjudged[k]) continue;
    admit[k] = unjudged[k] || gnc.unsupported == "admit";
    // Out of the first solve ("warm_start") or of the GNC solve (the others).
    graph.edges[k].weight = 0.0;
    if (admit[k] || gnc.unsupported != "warm_start") threshold[k] = 0.0;
  }
  const bool any = std::any_of(threshold.begin(), threshold.end(), [](double t) { return t > 0; });
  RobustReport local;
  const std::vector<Se2> initial = graph.world_from_node;
  const bool from_initial = any && gnc.start == "initial";
  const std::vector<double> levels =
      from_initial ? std::vector<double>{}
                   : AdmissionLevels(threshold, similarity, gnc.admission_step);
  SolveSummary total;
  if (from_initial) {
    // The GNC continuation warm-starts from the given estimate: no new initial guess.
    DecideAtInitial(graph, threshold, options.distance_epsilon_m);
    total = SolvePoseGraph(graph, ReweightingOptions(options, gnc));
    ++local.outer_iterations;
  } else if (!any) {
    total = SolvePoseGraph(graph, options);
  } else if (levels.empty()) {
    Graduate(graph, options, gnc, threshold, &total, &local);
  } else {
    SolveByAdmission(graph, options, gnc, threshold, similarity, levels, &total, &local);
  }
  const bool any_admit = std::any_of(admit.begin(), admit.end(), [](bool b) { return b; });
  if ((any || any_admit) && total.usable) {
    AdmitAtEstimate(graph, gnc_threshold, admit, gnc.admit_sigma, options.distance_epsilon_m,
                    &threshold);
  }
  if ((any || any_admit) && total.usable)
    FinalSolve(graph, options, gnc, threshold, initial, &total, &local);
  FillReport(graph, gnc_edge, unsupported, &local);
  if (report != nullptr) *report = std::move(local);
  return total;
}

}  // namespace rs
