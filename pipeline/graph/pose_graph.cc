#include "pipeline/graph/pose_graph.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

#include "pipeline/core/error.h"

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
struct DistanceCost {
  DistanceCost(double distance_m, double sigma_m, double epsilon_m)
      : z_m(distance_m), sigma(sigma_m), eps2_m2(epsilon_m * epsilon_m) {}

  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    using std::sqrt;
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    r[0] = (sqrt(dx * dx + dy * dy + T(eps2_m2)) - T(z_m)) / T(sigma);
    return true;
  }

  double z_m, sigma, eps2_m2;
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
      new DistanceCost(e.distance_m, e.sigma_m, epsilon_m));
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

}  // namespace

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

SolveSummary SolvePoseGraph(PoseGraph& graph, const SolverOptions& options) {
  const int n = static_cast<int>(graph.world_from_node.size());
  SolveSummary out;
  out.num_nodes = n;
  out.num_edges = static_cast<int>(graph.edges.size());
  for (const GraphEdge& e : graph.edges) {
    if (e.i < 0 || e.i >= n || e.j < 0 || e.j >= n || e.i == e.j) {
      throw std::invalid_argument("pose graph edge with invalid nodes " + std::to_string(e.i) +
                                  " -> " + std::to_string(e.j));
    }
  }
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
      problem.AddResidualBlock(cost, loss, blocks[e.i].data(), blocks[e.j].data());
    } else {
      owned_costs.emplace_back(cost);  // Not in the problem: freed here.
    }
    FamilyStats& s = stats[e.family];
    s.family = e.family;
    ++s.num_edges;
    s.initial_cost += 0.5 * SquaredResidual(cost, blocks[e.i], blocks[e.j]);
  }
  for (int k : graph.fixed_nodes) {
    if (k >= 0 && k < n && used[k]) problem.SetParameterBlockConstant(blocks[k].data());
  }

  if (problem.NumResidualBlocks() > 0) {
    ceres::Solver::Options solver_options;
    solver_options.minimizer_type = ceres::TRUST_REGION;
    solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    solver_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    solver_options.max_num_iterations = options.max_iterations;
    solver_options.function_tolerance = options.function_tolerance;
    solver_options.gradient_tolerance = options.gradient_tolerance;
    solver_options.parameter_tolerance = options.parameter_tolerance;
    solver_options.num_threads = options.num_threads;
    solver_options.logging_type = ceres::SILENT;
    solver_options.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    out.initial_cost = summary.initial_cost;
    out.final_cost = summary.final_cost;
    out.successful_iterations = summary.num_successful_steps;
    out.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
    out.termination = ceres::TerminationTypeToString(summary.termination_type);
    out.usable = summary.IsSolutionUsable();
    out.solve_time_s = summary.total_time_in_seconds;
  } else {
    out.termination = "CONVERGENCE";
    out.usable = true;
  }

  std::map<std::string, double> sum_sq, sum_dist_sq;
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    const GraphEdge& e = graph.edges[k];
    const double r2 = SquaredResidual(costs[k], blocks[e.i], blocks[e.j]);
    FamilyStats& s = stats[e.family];
    s.final_cost += 0.5 * r2;
    s.max_whitened = std::max(s.max_whitened, std::sqrt(r2));
    sum_sq[e.family] += r2;
    if (e.type == GraphEdge::Type::kDistance) {
      const double d = std::hypot(blocks[e.j][0] - blocks[e.i][0], blocks[e.j][1] - blocks[e.i][1]);
      sum_dist_sq[e.family] += (d - e.distance_m) * (d - e.distance_m);
    }
  }
  for (auto& kv : stats) {
    FamilyStats& s = kv.second;
    s.rms_whitened = std::sqrt(sum_sq[kv.first] / s.num_edges);
    s.rms_distance_error_m = std::sqrt(sum_dist_sq[kv.first] / s.num_edges);
    out.families.push_back(s);
  }
  for (int k = 0; k < n; ++k) {
    graph.world_from_node[k] = Se2(blocks[k][0], blocks[k][1], blocks[k][2]);
  }
  return out;
}

double DistanceResidual(const Se2& world_from_i, const Se2& world_from_j, double distance_m,
                        double sigma_m, double epsilon_m, Eigen::Vector3d* jacobian_i,
                        Eigen::Vector3d* jacobian_j) {
  ceres::AutoDiffCostFunction<DistanceCost, 1, 3, 3> cost(
      new DistanceCost(distance_m, sigma_m, epsilon_m));
  const Block a = ToBlock(world_from_i), b = ToBlock(world_from_j);
  const double* params[2] = {a.data(), b.data()};
  double r = 0.0;
  double ji[3], jj[3];
  double* jac[2] = {ji, jj};
  cost.Evaluate(params, &r, jac);
  if (jacobian_i) *jacobian_i = Eigen::Vector3d(ji[0], ji[1], ji[2]);
  if (jacobian_j) *jacobian_j = Eigen::Vector3d(jj[0], jj[1], jj[2]);
  return r;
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
      const double r = DistanceResidual(a, b, e.distance_m, e.sigma_m, distance_epsilon_m);
      total += 0.5 * r * r;
    }
  }
  return total;
}

}  // namespace rs
