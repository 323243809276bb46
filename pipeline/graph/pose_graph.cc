#include "pipeline/graph/pose_graph.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <unordered_set>

#include "pipeline/core/error.h"
#include "pipeline/graph/initialize.h"

namespace rs {
namespace {

// Wraps an angle to [-pi, pi) for doubles and Jets alike.
template <typename T>
T WrapAngle(const T& a) {
  using std::floor;
  const T two_pi(2.0 * kPi);
  return a - two_pi * floor((a + T(kPi)) / two_pi);
}

// Parameter block (x_m, y_m, theta_rad): Euclidean in translation, heading kept in [-pi, pi).
struct PoseBlockPlus {
  template <typename T>
  bool Plus(const T* x, const T* delta, T* out) const {
    out[0] = x[0] + delta[0];
    out[1] = x[1] + delta[1];
    out[2] = WrapAngle(x[2] + delta[2]);
    return true;
  }
  template <typename T>
  bool Minus(const T* y, const T* x, T* delta) const {
    delta[0] = y[0] - x[0];
    delta[1] = y[1] - x[1];
    delta[2] = WrapAngle(y[2] - x[2]);
    return true;
  }
};

// Relative-pose residual in g2o's convention (see Se2Residual in the header).
struct Se2Cost {
  Se2Cost(const Se2& i_from_j, const Eigen::Matrix3d& sqrt_information)
      : x_m(i_from_j.x()),
        y_m(i_from_j.y()),
        theta_rad(i_from_j.theta()),
        sqrt_info(sqrt_information) {}

  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    using std::cos;
    using std::sin;
    const T ca = cos(a[2]), sa = sin(a[2]);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    // R_i^T (t_j - t_i) - t_ij, then rotated into the measured frame j: R_ij^T (...).
    const T ex = ca * dx + sa * dy - T(x_m);
    const T ey = -sa * dx + ca * dy - T(y_m);
    const double cm = std::cos(theta_rad), sm = std::sin(theta_rad);
    T e[3] = {cm * ex + sm * ey, -sm * ex + cm * ey, WrapAngle(b[2] - a[2] - T(theta_rad))};
    for (int k = 0; k < 3; ++k) {
      r[k] = T(sqrt_info(k, 0)) * e[0] + T(sqrt_info(k, 1)) * e[1] + T(sqrt_info(k, 2)) * e[2];
    }
    return true;
  }

  double x_m, y_m, theta_rad;
  Eigen::Matrix3d sqrt_info;
};

// Distance residual (sqrt(|p_j - p_i|^2 + eps^2) - z) / sigma. The smoothed norm keeps the
// derivative finite (zero) at p_i == p_j, where the plain norm's gradient d/|d| is 0/0.
// Within form: the excess over z is clamped at zero (no cost, no gradient inside the bound);
// the cost 0.5 r^2 is continuously differentiable at the bound. The end points are the node
// positions moved by the lever arms end_i, end_j (node frames; GraphEdge::end_i_m).
struct DistanceCost {
  DistanceCost(double distance_m, double sigma_m, double epsilon_m, DistanceForm form,
               const Eigen::Vector2d& end_i = Eigen::Vector2d::Zero(),
               const Eigen::Vector2d& end_j = Eigen::Vector2d::Zero())
      : z_m(distance_m),
        sigma(sigma_m),
        eps2_m2(epsilon_m * epsilon_m),
        within(form == DistanceForm::kWithin),
        lever_i(end_i),
        lever_j(end_j),
        levers(!end_i.isZero(0.0) || !end_j.isZero(0.0)) {}

  // The end point of pose x with lever arm l: t + R(theta) l.
  template <typename T>
  static void End(const T* x, const Eigen::Vector2d& l, T* p) {
    using std::cos;
    using std::sin;
    const T c = cos(x[2]), s = sin(x[2]);
    p[0] = x[0] + c * l.x() - s * l.y();
    p[1] = x[1] + s * l.x() + c * l.y();
  }

  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    using std::sqrt;
    T pa[2] = {a[0], a[1]}, pb[2] = {b[0], b[1]};
    if (levers) {
      End(a, lever_i, pa);
      End(b, lever_j, pb);
    }
    const T dx = pb[0] - pa[0], dy = pb[1] - pa[1];
    T excess = sqrt(dx * dx + dy * dy + T(eps2_m2)) - T(z_m);
    if (within && excess < T(0.0)) excess = T(0.0);
    r[0] = excess / T(sigma);
    return true;
  }

  double z_m, sigma, eps2_m2;
  bool within;
  Eigen::Vector2d lever_i, lever_j;
  bool levers;
};

// S with S^T S = information, for symmetric positive semi-definite information
// (negative eigenvalues from round-off are clamped to zero).
Eigen::Matrix3d SqrtInformation(const Eigen::Matrix3d& information) {
  const Eigen::Matrix3d sym = 0.5 * (information + information.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(sym);
  const Eigen::Vector3d sqrt_values = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return sqrt_values.asDiagonal() * eig.eigenvectors().transpose();
}

ceres::CostFunction* MakeCost(const GraphEdge& e, double epsilon_m) {
  if (e.type == GraphEdge::Type::kSe2) {
    return new ceres::AutoDiffCostFunction<Se2Cost, 3, 3, 3>(
        new Se2Cost(e.i_from_j, SqrtInformation(e.information)));
  }
  return new ceres::AutoDiffCostFunction<DistanceCost, 1, 3, 3>(
      new DistanceCost(e.distance_m, e.sigma_m, epsilon_m, e.form, e.end_i_m, e.end_j_m));
}

// Value and Jacobians of one distance cost at two poses.
double EvaluateDistance(const Se2& world_from_i, const Se2& world_from_j, DistanceCost* functor,
                        Eigen::Vector3d* jacobian_i, Eigen::Vector3d* jacobian_j) {
  ceres::AutoDiffCostFunction<DistanceCost, 1, 3, 3> cost(functor);
  const std::array<double, 3> a = {world_from_i.x(), world_from_i.y(), world_from_i.theta()};
  const std::array<double, 3> b = {world_from_j.x(), world_from_j.y(), world_from_j.theta()};
  const double* params[2] = {a.data(), b.data()};
  double r = 0.0;
  double ji[3], jj[3];
  double* jac[2] = {ji, jj};
  cost.Evaluate(params, &r, jac);
  if (jacobian_i) *jacobian_i = Eigen::Vector3d(ji[0], ji[1], ji[2]);
  if (jacobian_j) *jacobian_j = Eigen::Vector3d(jj[0], jj[1], jj[2]);
  return r;
}

std::unique_ptr<ceres::LossFunction> MakeLoss(const LossSpec* spec) {
  if (spec == nullptr || spec->type == "none" || spec->type == "gnc") return nullptr;
  if (spec->type == "huber") return std::make_unique<ceres::HuberLoss>(spec->scale);
  if (spec->type == "cauchy") return std::make_unique<ceres::CauchyLoss>(spec->scale);
  throw std::invalid_argument("unknown robust loss '" + spec->type + "'");
}

using Block = std::array<double, 3>;

Block ToBlock(const Se2& t) { return {t.x(), t.y(), t.theta()}; }

// Squared norm of the whitened residual of one edge.
double SquaredResidual(ceres::CostFunction* cost, const Block& a, const Block& b) {
  const double* params[2] = {a.data(), b.data()};
  double r[3] = {0.0, 0.0, 0.0};
  cost->Evaluate(params, r, nullptr);
  const int n = cost->num_residuals();
  double s = 0.0;
  for (int k = 0; k < n; ++k) s += r[k] * r[k];
  return s;
}

// Robust cost (Ceres convention, 0.5 sum rho(|r|^2)) at the current block values.
double ProblemCost(ceres::Problem& problem) {
  double cost = 0.0;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  return cost;
}

// Sets the blocks to the initial estimate of options.initialization; returns its name.
std::string Initialize(const PoseGraph& graph, const SolverOptions& options,
                       ceres::Problem& problem, std::vector<Block>* blocks) {
  const std::string& mode = options.initialization;
  if (mode == "given" || problem.NumResidualBlocks() == 0) return "given";
  // The orientation-first guess ignores distance edges, so with radio closures in the graph
  // auto keeps the given estimate: it may already be a radio solution (the fused graph starts
  // from WiFi SLAM), and a least-squares cost that counts the closures GNC will reject is no
  // fair comparison.
  const auto is_distance = [](const GraphEdge& e) { return e.type == GraphEdge::Type::kDistance; };
  if (mode == "auto" && std::any_of(graph.edges.begin(), graph.edges.end(), is_distance)) {
    return "given";
  }
  const std::vector<Se2> guess =
      mode == "spanning_tree" ? SpanningTreeGuess(graph) : OrientationFirstGuess(graph);
  const std::vector<Block> given = *blocks;
  const double given_cost = mode == "auto" ? ProblemCost(problem) : 0.0;
  for (size_t k = 0; k < guess.size(); ++k) (*blocks)[k] = ToBlock(guess[k]);
  if (mode != "auto") return mode;
  // Ties (e.g. an odometry chain, where both guesses are the same poses) keep the given one.
  if (ProblemCost(problem) < given_cost * (1.0 - 1e-9)) return "orientation_first";
  *blocks = given;
  return "given";
}

struct MinimizerRun {
  ceres::Solver::Summary summary;
  std::string name;
};

// The residual blocks of the chain preconditioner (linear_solver "cgnr_chain").
using ChainBlocks = std::unordered_set<ceres::ResidualBlockId>;

// Linear solver options of a step: sparse normal Cholesky, or CGNR with the chain's factor as
// the preconditioner (SolverOptions::linear_solver).
void SetLinearSolver(const SolverOptions& options, const ChainBlocks& chain,
                     ceres::Solver::Options* o) {
  o->sparse_linear_algebra_library_type =
      options.sparse_backend == "eigen_sparse" ? ceres::EIGEN_SPARSE : ceres::SUITE_SPARSE;
  if (options.linear_solver != "cgnr_chain" || chain.empty()) {
    o->linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    return;
  }
  o->linear_solver_type = ceres::CGNR;
  o->preconditioner_type = ceres::SUBSET;
  o->residual_blocks_for_subset_preconditioner = chain;
}

MinimizerRun Minimize(ceres::Problem& problem, const SolverOptions& options, bool dogleg,
                      int max_iterations, const ChainBlocks& chain) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = dogleg ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  SetLinearSolver(options, chain, &o);
  o.max_num_iterations = max_iterations;
  o.function_tolerance = options.function_tolerance;
  o.gradient_tolerance = options.gradient_tolerance;
  o.parameter_tolerance = options.parameter_tolerance;
  o.num_threads = options.num_threads;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  MinimizerRun run;
  run.name = dogleg ? "dogleg" : "levenberg_marquardt";
  ceres::Solve(o, &problem, &run.summary);
  return run;
}

// The first minimizer, then the other from its result if it stopped at the iteration cap.
void RunMinimizers(ceres::Problem& problem, const SolverOptions& options, const ChainBlocks& chain,
                   SolveSummary* out) {
  const bool dogleg = options.trust_region == "dogleg";
  std::vector<MinimizerRun> runs = {
      Minimize(problem, options, dogleg, options.max_iterations, chain)};
  if (runs.back().summary.termination_type == ceres::NO_CONVERGENCE &&
      options.fallback_iterations > 0) {
    runs.push_back(Minimize(problem, options, !dogleg, options.fallback_iterations, chain));
  }
  out->initial_cost = runs.front().summary.initial_cost;
  for (const MinimizerRun& r : runs) {
    out->strategy += (out->strategy.empty() ? "" : "+") + r.name;
    out->successful_iterations += r.summary.num_successful_steps;
    out->iterations += r.summary.num_successful_steps + r.summary.num_unsuccessful_steps;
    out->solve_time_s += r.summary.total_time_in_seconds;
  }
  const ceres::Solver::Summary& last = runs.back().summary;
  out->final_cost = last.final_cost;
  out->termination = ceres::TerminationTypeToString(last.termination_type);
  out->usable = last.IsSolutionUsable();
  if (last.termination_type != ceres::CONVERGENCE) {
    out->warnings.push_back(out->termination + " after " + std::to_string(out->iterations) +
                            " iterations (" + out->strategy + "): " + last.message);
  }
}

}  // namespace

void CheckSolverOptions(const SolverOptions& o) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("solver option " + what);
  };
  require(o.initialization == "given" || o.initialization == "spanning_tree" ||
              o.initialization == "orientation_first" || o.initialization == "auto",
          "initialization must be given, spanning_tree, orientation_first or auto");
  require(o.trust_region == "levenberg_marquardt" || o.trust_region == "dogleg",
          "trust_region must be levenberg_marquardt or dogleg");
  require(o.sparse_backend == "suite_sparse" || o.sparse_backend == "eigen_sparse",
          "sparse_backend must be suite_sparse or eigen_sparse");
  require(o.linear_solver == "sparse_cholesky" || o.linear_solver == "cgnr_chain",
          "linear_solver must be sparse_cholesky or cgnr_chain");
  require(o.max_iterations >= 1, "max_iterations must be >= 1");
  require(o.fallback_iterations >= 0, "fallback_iterations must be >= 0");
}

const LossSpec* FindLoss(const std::vector<LossSpec>& losses, const std::string& family) {
  for (const LossSpec& l : losses) {
    if (l.family == family) return &l;
  }
  for (const LossSpec& l : losses) {
    if (l.family == "*") return &l;
  }
  return nullptr;
}

bool ParseLossSpec(const std::string& text, LossSpec* spec) {
  const std::vector<std::string> f = SplitFields(text, ':');
  if (f.size() < 2 || f.size() > 3 || f[0].empty()) return false;
  LossSpec s;
  s.family = f[0];
  s.type = f[1];
  if (s.type != "none" && s.type != "huber" && s.type != "cauchy" && s.type != "gnc") return false;
  if (f.size() == 3) {
    if (!ParseDouble(f[2], &s.scale) || !(s.scale > 0.0)) return false;
  } else if (s.type != "none") {
    return false;
  }
  *spec = s;
  return true;
}

namespace {

// Throws std::invalid_argument for an edge whose nodes are out of range or equal.
void CheckEdgeNodes(const PoseGraph& graph, int n) {
  for (const GraphEdge& e : graph.edges) {
    if (e.i < 0 || e.i >= n || e.j < 0 || e.j >= n || e.i == e.j) {
      throw std::invalid_argument("pose graph edge with invalid nodes " + std::to_string(e.i) +
                                  " -> " + std::to_string(e.j));
    }
  }
}

// Final cost, largest and rms whitened residual and rms distance error per family, appended to
// out->families in family order.
void FinalFamilyStats(const PoseGraph& graph, const std::vector<ceres::CostFunction*>& costs,
                      const std::vector<Block>& blocks, std::map<std::string, FamilyStats>* stats,
                      SolveSummary* out) {
  std::map<std::string, double> sum_sq, sum_dist_sq;
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    const GraphEdge& e = graph.edges[k];
    const double r2 = SquaredResidual(costs[k], blocks[e.i], blocks[e.j]);
    FamilyStats& s = (*stats)[e.family];
    s.final_cost += 0.5 * r2;
    s.max_whitened = std::max(s.max_whitened, std::sqrt(r2));
    sum_sq[e.family] += r2;
    if (e.type == GraphEdge::Type::kDistance) {
      const auto [p_i, p_j] = DistanceEnds(Se2(blocks[e.i][0], blocks[e.i][1], blocks[e.i][2]),
                                           Se2(blocks[e.j][0], blocks[e.j][1], blocks[e.j][2]), e);
      const double d = (p_j - p_i).norm();
      double error = d - e.distance_m;
      if (e.form == DistanceForm::kWithin) error = std::max(0.0, error);
      sum_dist_sq[e.family] += error * error;
    }
  }
  for (auto& kv : *stats) {
    FamilyStats& s = kv.second;
    s.rms_whitened = std::sqrt(sum_sq[kv.first] / s.num_edges);
    s.rms_distance_error_m = std::sqrt(sum_dist_sq[kv.first] / s.num_edges);
    out->families.push_back(s);
  }
}

}  // namespace

SolveSummary SolvePoseGraph(PoseGraph& graph, const SolverOptions& options) {
  CheckSolverOptions(options);
  const int n = static_cast<int>(graph.world_from_node.size());
  SolveSummary out;
  out.num_nodes = n;
  out.num_edges = static_cast<int>(graph.edges.size());
  CheckEdgeNodes(graph, n);
  std::vector<Block> blocks(n);
  for (int k = 0; k < n; ++k) blocks[k] = ToBlock(graph.world_from_node[k]);

  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::AutoDiffManifold<PoseBlockPlus, 3, 3> manifold;

  std::map<std::string, std::unique_ptr<ceres::LossFunction>> losses;
  std::map<std::string, FamilyStats> stats;
  std::vector<std::unique_ptr<ceres::LossFunction>> scaled;       // Per weighted edge.
  std::vector<std::unique_ptr<ceres::CostFunction>> owned_costs;  // Of weight-0 edges.
  std::vector<ceres::CostFunction*> costs;
  costs.reserve(graph.edges.size());
  std::vector<bool> used(n, false);
  ChainBlocks chain;
  for (const GraphEdge& e : graph.edges) {
    if (!losses.count(e.family)) losses[e.family] = MakeLoss(FindLoss(options.losses, e.family));
    ceres::CostFunction* cost = MakeCost(e, options.distance_epsilon_m);
    costs.push_back(cost);
    for (int k : {e.i, e.j}) {
      if (!used[k]) problem.AddParameterBlock(blocks[k].data(), 3, &manifold);
      used[k] = true;
    }
    ceres::LossFunction* loss = losses[e.family].get();
    if (e.weight != 1.0) {
      scaled.push_back(
          std::make_unique<ceres::ScaledLoss>(loss, e.weight, ceres::DO_NOT_TAKE_OWNERSHIP));
      loss = scaled.back().get();
    }
    if (e.weight > 0.0) {
      const ceres::ResidualBlockId id =
          problem.AddResidualBlock(cost, loss, blocks[e.i].data(), blocks[e.j].data());
      if (e.type == GraphEdge::Type::kSe2 && std::abs(e.i - e.j) == 1) chain.insert(id);
    } else {
      owned_costs.emplace_back(cost);  // Not in the problem: freed here.
    }
    FamilyStats& s = stats[e.family];
    s.family = e.family;
    ++s.num_edges;
  }
  for (int k : graph.fixed_nodes) {
    if (k >= 0 && k < n && used[k]) problem.SetParameterBlockConstant(blocks[k].data());
  }

  out.initialization = Initialize(graph, options, problem, &blocks);
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    const GraphEdge& e = graph.edges[k];
    stats[e.family].initial_cost += 0.5 * SquaredResidual(costs[k], blocks[e.i], blocks[e.j]);
  }
  if (problem.NumResidualBlocks() > 0) {
    RunMinimizers(problem, options, chain, &out);
  } else {
    out.termination = "CONVERGENCE";
    out.usable = true;
  }

  FinalFamilyStats(graph, costs, blocks, &stats, &out);
  for (int k = 0; k < n; ++k) {
    graph.world_from_node[k] = Se2(blocks[k][0], blocks[k][1], blocks[k][2]);
  }
  return out;
}

double DistanceResidual(const Se2& world_from_i, const Se2& world_from_j, double distance_m,
                        double sigma_m, double epsilon_m, Eigen::Vector3d* jacobian_i,
                        Eigen::Vector3d* jacobian_j) {
  return EvaluateDistance(world_from_i, world_from_j,
                          new DistanceCost(distance_m, sigma_m, epsilon_m, DistanceForm::kGaussian),
                          jacobian_i, jacobian_j);
}

double DistanceEdgeResidual(const Se2& world_from_i, const Se2& world_from_j, const GraphEdge& e,
                            double epsilon_m, Eigen::Vector3d* jacobian_i,
                            Eigen::Vector3d* jacobian_j) {
  return EvaluateDistance(
      world_from_i, world_from_j,
      new DistanceCost(e.distance_m, e.sigma_m, epsilon_m, e.form, e.end_i_m, e.end_j_m),
      jacobian_i, jacobian_j);
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> DistanceEnds(const Se2& world_from_i,
                                                         const Se2& world_from_j,
                                                         const GraphEdge& e) {
  return {world_from_i * e.end_i_m, world_from_j * e.end_j_m};
}

Eigen::Vector3d Se2Residual(const Se2& world_from_i, const Se2& world_from_j, const Se2& i_from_j,
                            const Eigen::Matrix3d& information) {
  const Se2Cost cost(i_from_j, SqrtInformation(information));
  const Block a = ToBlock(world_from_i), b = ToBlock(world_from_j);
  Eigen::Vector3d r;
  cost(a.data(), b.data(), r.data());
  return r;
}

double GraphCost(const PoseGraph& graph, double distance_epsilon_m) {
  double total = 0.0;
  for (const GraphEdge& e : graph.edges) {
    const Se2& a = graph.world_from_node.at(e.i);
    const Se2& b = graph.world_from_node.at(e.j);
    if (e.type == GraphEdge::Type::kSe2) {
      total += 0.5 * Se2Residual(a, b, e.i_from_j, e.information).squaredNorm();
    } else {
      const double r = DistanceEdgeResidual(a, b, e, distance_epsilon_m);
      total += 0.5 * r * r;
    }
  }
  return total;
}

}  // namespace rs
