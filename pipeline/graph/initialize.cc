#include "pipeline/graph/initialize.h"

#include <Eigen/LU>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cmath>
#include <deque>

namespace rs {
namespace {

constexpr int kFixed = -1;      // Node held at its given estimate.
constexpr int kUnreached = -2;  // No SE2 path to a fixed node: keeps its estimate.

struct Tree {
  std::vector<int> parent_edge;  // Edge index that reached the node; -1 for roots/unreached.
  std::vector<bool> reached;
  std::vector<int> order;  // Breadth-first order (roots first).
};

// Breadth-first spanning tree over SE2 edges from the fixed nodes.
Tree BuildTree(const PoseGraph& g) {
  const int n = static_cast<int>(g.world_from_node.size());
  std::vector<std::vector<int>> adjacent(n);
  for (size_t k = 0; k < g.edges.size(); ++k) {
    const GraphEdge& e = g.edges[k];
    if (e.type != GraphEdge::Type::kSe2) continue;
    adjacent[e.i].push_back(static_cast<int>(k));
    adjacent[e.j].push_back(static_cast<int>(k));
  }
  Tree t{std::vector<int>(n, -1), std::vector<bool>(n, false), {}};
  std::deque<int> queue;
  for (int f : g.fixed_nodes) {
    if (f >= 0 && f < n && !t.reached[f]) {
      t.reached[f] = true;
      queue.push_back(f);
    }
  }
  while (!queue.empty()) {
    const int a = queue.front();
    queue.pop_front();
    t.order.push_back(a);
    for (int k : adjacent[a]) {
      const GraphEdge& e = g.edges[k];
      const int b = e.i == a ? e.j : e.i;
      if (t.reached[b]) continue;
      t.reached[b] = true;
      t.parent_edge[b] = k;
      queue.push_back(b);
    }
  }
  return t;
}

// world_from_b from world_from_a across edge e (either direction).
Se2 Across(const GraphEdge& e, int a, const Se2& world_from_a) {
  return e.i == a ? world_from_a * e.i_from_j : world_from_a * e.i_from_j.Inverse();
}

// Unknown index per node: 0.. for free reached nodes, kFixed or kUnreached otherwise.
std::vector<int> Unknowns(const PoseGraph& g, const Tree& t, int* count) {
  const int n = static_cast<int>(g.world_from_node.size());
  std::vector<int> index(n, kUnreached);
  for (int f : g.fixed_nodes) {
    if (f >= 0 && f < n) index[f] = kFixed;
  }
  *count = 0;
  for (int v = 0; v < n; ++v) {
    if (index[v] != kFixed && t.reached[v]) index[v] = (*count)++;
  }
  return index;
}

// Marginal covariance of an edge (information inverted; a singular one is regularised).
Eigen::Matrix3d Covariance(const Eigen::Matrix3d& information) {
  Eigen::FullPivLU<Eigen::Matrix3d> lu(information);
  if (lu.isInvertible()) return lu.inverse();
  return (information + 1e-9 * Eigen::Matrix3d::Identity()).inverse();
}

// Solves the weighted linear least-squares problem sum_e |A_e x - b_e|^2_W (assembled as
// normal equations H x = g by the caller). Returns false if H is singular.
bool SolveNormal(int size, const std::vector<Eigen::Triplet<double>>& h, const Eigen::VectorXd& rhs,
                 Eigen::VectorXd* x) {
  Eigen::SparseMatrix<double> m(size, size);
  m.setFromTriplets(h.begin(), h.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(m);
  if (ldlt.info() != Eigen::Success) return false;
  *x = ldlt.solve(rhs);
  return ldlt.info() == Eigen::Success && x->allFinite();
}

// Adds w (x_b - x_a - c) to normal equations of `dim`-vector unknowns (fixed values folded in).
template <int D>
void AddDifference(int a, int b, const Eigen::Matrix<double, D, 1>& value_a,
                   const Eigen::Matrix<double, D, 1>& value_b, const Eigen::Matrix<double, D, D>& w,
                   const Eigen::Matrix<double, D, 1>& c, const std::vector<int>& index,
                   std::vector<Eigen::Triplet<double>>* h, Eigen::VectorXd* rhs) {
  const int ua = index[a], ub = index[b];
  Eigen::Matrix<double, D, 1> known = c;  // x_b - x_a = c, known parts moved to the right.
  if (ua < 0) known += value_a;
  if (ub < 0) known -= value_b;
  for (int r = 0; r < D; ++r) {
    for (int s = 0; s < D; ++s) {
      if (ua >= 0) h->emplace_back(D * ua + r, D * ua + s, w(r, s));
      if (ub >= 0) h->emplace_back(D * ub + r, D * ub + s, w(r, s));
      if (ua >= 0 && ub >= 0) {
        h->emplace_back(D * ua + r, D * ub + s, -w(r, s));
        h->emplace_back(D * ub + r, D * ua + s, -w(r, s));
      }
    }
  }
  const Eigen::Matrix<double, D, 1> wk = w * known;
  if (ub >= 0) rhs->segment<D>(D * ub) += wk;
  if (ua >= 0) rhs->segment<D>(D * ua) -= wk;
}

}  // namespace

std::vector<Se2> SpanningTreeGuess(const PoseGraph& graph) {
  const Tree t = BuildTree(graph);
  std::vector<Se2> out = graph.world_from_node;
  for (int v : t.order) {
    const int k = t.parent_edge[v];
    if (k < 0) continue;
    const GraphEdge& e = graph.edges[k];
    const int parent = e.i == v ? e.j : e.i;
    out[v] = Across(e, parent, out[parent]);
  }
  return out;
}

std::vector<Se2> OrientationFirstGuess(const PoseGraph& graph) {
  const Tree t = BuildTree(graph);
  const std::vector<Se2> tree = SpanningTreeGuess(graph);
  int count = 0;
  const std::vector<int> index = Unknowns(graph, t, &count);
  std::vector<Se2> out = graph.world_from_node;
  if (count == 0) return out;

  // Unwrapped headings along the tree (the fixed nodes' own headings as roots).
  std::vector<double> tree_theta(out.size(), 0.0);
  for (int v : t.order) {
    const int k = t.parent_edge[v];
    if (k < 0) {
      tree_theta[v] = graph.world_from_node[v].theta();
      continue;
    }
    const GraphEdge& e = graph.edges[k];
    const int parent = e.i == v ? e.j : e.i;
    const double d = e.i == parent ? e.i_from_j.theta() : -e.i_from_j.theta();
    tree_theta[v] = tree_theta[parent] + d;
  }

  // Step 1: headings.
  std::vector<Eigen::Triplet<double>> h;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(count);
  std::vector<Eigen::Matrix3d> covariance(graph.edges.size());
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    const GraphEdge& e = graph.edges[k];
    if (e.type != GraphEdge::Type::kSe2 || !t.reached[e.i] || !t.reached[e.j]) continue;
    covariance[k] = Covariance(e.information);
    const double w = 1.0 / std::max(covariance[k](2, 2), 1e-12);
    const double raw = e.i_from_j.theta();
    const double winding = std::round((tree_theta[e.j] - tree_theta[e.i] - raw) / (2.0 * kPi));
    AddDifference<1>(e.i, e.j, Eigen::Matrix<double, 1, 1>(tree_theta[e.i]),
                     Eigen::Matrix<double, 1, 1>(tree_theta[e.j]), Eigen::Matrix<double, 1, 1>(w),
                     Eigen::Matrix<double, 1, 1>(raw + 2.0 * kPi * winding), index, &h, &rhs);
  }
  Eigen::VectorXd theta;
  if (!SolveNormal(count, h, rhs, &theta)) return tree;
  std::vector<double> heading(out.size(), 0.0);
  for (size_t v = 0; v < out.size(); ++v) {
    heading[v] = index[v] >= 0 ? theta[index[v]] : graph.world_from_node[v].theta();
  }

  // Step 2: positions, t_j - t_i = R_i t_ij, residual rotated into the world frame.
  h.clear();
  Eigen::VectorXd prhs = Eigen::VectorXd::Zero(2 * count);
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    const GraphEdge& e = graph.edges[k];
    if (e.type != GraphEdge::Type::kSe2 || !t.reached[e.i] || !t.reached[e.j]) continue;
    const Eigen::Matrix2d info_t = covariance[k].topLeftCorner<2, 2>().inverse();
    // The error is measured in the edge's target frame R_i R_ij (see Se2Residual).
    const double a = heading[e.i] + e.i_from_j.theta();
    const Eigen::Matrix2d r = Se2(0, 0, a).rotation();
    const Eigen::Matrix2d w = r * info_t * r.transpose();
    const Eigen::Vector2d c = Se2(0, 0, heading[e.i]).rotation() * e.i_from_j.translation();
    AddDifference<2>(e.i, e.j, graph.world_from_node[e.i].translation(),
                     graph.world_from_node[e.j].translation(), w, c, index, &h, &prhs);
  }
  Eigen::VectorXd p;
  if (!SolveNormal(2 * count, h, prhs, &p)) return tree;
  for (size_t v = 0; v < out.size(); ++v) {
    if (index[v] >= 0) out[v] = Se2(p[2 * index[v]], p[2 * index[v] + 1], heading[v]);
  }
  return out;
}

}  // namespace rs
