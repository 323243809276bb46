#include "pipeline/graph/session_placement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <stdexcept>

#include "pipeline/core/align.h"
#include "pipeline/graph/graph_builder.h"

namespace rs {

void SessionPlacementOptions::Visit(FieldVisitor& v) {
  v.Field("enabled", &enabled,
          "place the sessions of a multi-session graph (session_link none) from their radio "
          "closures before the joint solve");
  v.Field("model", &model,
          "se2 (each session's heading unknown) | translation (headings share a frame, e.g. "
          "compass PDR)");
  v.Field("inlier_sigma", &inlier_sigma,
          "inlier threshold on |p_a - T p_b| / sqrt(mean^2 + sigma^2) of a closure (sigmas)");
  v.Field("min_inliers", &min_inliers,
          "inlier closures needed to merge two components of sessions");
  v.Field("min_inlier_share", &min_inlier_share,
          "share of the closures between two components that must be inliers to merge them");
  v.Field("min_baseline_sigma", &min_baseline_sigma,
          "se2: skip samples whose two closures are closer than this many noise scales");
  v.Field("max_hypotheses", &max_hypotheses, "RANSAC hypotheses per registration");
  v.Field("seed", &seed, "RANSAC sampling seed (se2)");
  v.Field("max_refinements", &max_refinements, "truncated least-squares refinement rounds");
}

void SessionPlacementOptions::Check() const {
  Require(model == "se2" || model == "translation", "model", "must be se2 or translation");
  Require(std::isfinite(inlier_sigma) && inlier_sigma > 0.0, "inlier_sigma", "must be > 0");
  Require(min_inliers >= 1, "min_inliers", "must be >= 1");
  Require(min_inlier_share >= 0.0 && min_inlier_share <= 1.0, "min_inlier_share",
          "must be in [0, 1]");
  Require(std::isfinite(min_baseline_sigma) && min_baseline_sigma >= 0.0, "min_baseline_sigma",
          "must be >= 0");
  Require(max_hypotheses >= 1, "max_hypotheses", "must be >= 1");
  Require(max_refinements >= 0, "max_refinements", "must be >= 0");
}

namespace {

// One registration problem: closures from the candidate session (b, its frame) to placed
// sessions (a, world frame), with noise scale s.
struct Matches {
  std::vector<Eigen::Vector2d> a, b;
  std::vector<double> scale, similarity;
  std::vector<int> closure;  // Index into the input closures.
  std::vector<int> other;    // The placed session of each match.
};

struct Registration {
  Se2 world_from_session;
  std::vector<bool> inlier;
  int num_inliers = 0;
  double score = 0.0;  // MSAC: sum min(r^2, c^2).
};

double Whitened(const Matches& m, size_t k, const Se2& t) {
  return (m.a[k] - t * m.b[k]).norm() / m.scale[k];
}

Registration Score(const Matches& m, const Se2& t, double c) {
  Registration r;
  r.world_from_session = t;
  r.inlier.assign(m.a.size(), false);
  for (size_t k = 0; k < m.a.size(); ++k) {
    const double w = Whitened(m, k, t);
    r.inlier[k] = w <= c;
    r.num_inliers += r.inlier[k];
    r.score += std::min(w * w, c * c);
  }
  return r;
}

// The se2 hypothesis of matches k and l (a ~ T b for both), or false when degenerate.
bool TwoPoint(const Matches& m, size_t k, size_t l, double min_baseline_sigma, Se2* t) {
  const Eigen::Vector2d da = m.a[l] - m.a[k], db = m.b[l] - m.b[k];
  const double min_baseline = min_baseline_sigma * std::max(m.scale[k], m.scale[l]);
  if (da.norm() < min_baseline || db.norm() < min_baseline) return false;
  const double theta = std::atan2(da.y(), da.x()) - std::atan2(db.y(), db.x());
  const Se2 rotation(0.0, 0.0, theta);
  const Eigen::Vector2d tr =
      0.5 * (m.a[k] + m.a[l]) - rotation.rotation() * (0.5 * (m.b[k] + m.b[l]));
  *t = Se2(tr.x(), tr.y(), theta);
  return true;
}

// RANSAC hypotheses (see the header), best MSAC score; first best wins ties.
Registration Ransac(const Matches& m, const SessionPlacementOptions& o, std::mt19937* rng) {
  const double c = o.inlier_sigma;
  Registration best = Score(m, Se2(), c);
  best.score = std::numeric_limits<double>::infinity();
  const auto consider = [&](const Se2& t) {
    Registration r = Score(m, t, c);
    if (r.score < best.score) best = std::move(r);
  };
  const size_t n = m.a.size();
  if (o.model == "translation") {
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t x, size_t y) { return m.similarity[x] > m.similarity[y]; });
    order.resize(std::min<size_t>(n, o.max_hypotheses));
    for (size_t k : order) {
      const Eigen::Vector2d t = m.a[k] - m.b[k];
      consider(Se2(t.x(), t.y(), 0.0));
    }
    return best;
  }
  Se2 t;
  if (n * (n - 1) / 2 <= static_cast<size_t>(o.max_hypotheses)) {
    for (size_t k = 0; k < n; ++k) {
      for (size_t l = k + 1; l < n; ++l) {
        if (TwoPoint(m, k, l, o.min_baseline_sigma, &t)) consider(t);
      }
    }
    return best;
  }
  std::uniform_int_distribution<size_t> pick(0, n - 1);
  for (int h = 0; h < o.max_hypotheses; ++h) {
    const size_t k = pick(*rng), l = pick(*rng);
    if (k != l && TwoPoint(m, k, l, o.min_baseline_sigma, &t)) consider(t);
  }
  return best;
}

// Truncated least squares by alternation: weighted rigid fit on the inliers (weights 1/s^2,
// so the fit minimises their sum r^2), re-classify, until the inlier set is stable. Each round
// lowers the TLS cost sum min(r^2, c^2).
Registration Refine(const Matches& m, Registration r, const SessionPlacementOptions& o) {
  const bool rotate = o.model == "se2";
  for (int round = 0; round < o.max_refinements; ++round) {
    if (r.num_inliers < (rotate ? 2 : 1)) break;
    std::vector<double> w(m.a.size(), 0.0);
    for (size_t k = 0; k < w.size(); ++k) {
      if (r.inlier[k]) w[k] = 1.0 / (m.scale[k] * m.scale[k]);
    }
    Registration next = Score(m, AlignSe2Weighted(m.b, m.a, w, rotate), o.inlier_sigma);
    if (!(next.score < r.score)) break;
    const bool same = next.inlier == r.inlier;
    r = std::move(next);
    if (same) break;
  }
  return r;
}

class Placer {
 public:
  Placer(int num_sessions, const std::vector<PlacementNode>& nodes,
         const std::vector<PlacementClosure>& closures, const SessionPlacementOptions& options,
         const std::vector<PlacementTie>& ties)
      : n_(num_sessions), nodes_(nodes), ties_(ties), options_(options), rng_(options.seed) {
    for (const PlacementTie& t : ties) {
      for (int v : {t.i, t.j}) {
        if (v < 0 || v >= static_cast<int>(nodes.size())) {
          throw std::invalid_argument("PlaceSessions: tie node index out of range");
        }
      }
    }
    for (size_t k = 0; k < closures.size(); ++k) {
      const PlacementClosure& c = closures[k];
      for (int v : {c.i, c.j}) {
        if (v < 0 || v >= static_cast<int>(nodes.size())) {
          throw std::invalid_argument("PlaceSessions: closure node index out of range");
        }
      }
      if (nodes[c.i].session != nodes[c.j].session) cross_.push_back(static_cast<int>(k));
    }
    for (const PlacementNode& node : nodes) {
      if (node.session < 0 || node.session >= n_) {
        throw std::invalid_argument("PlaceSessions: node session out of range");
      }
    }
    closures_ = &closures;
    out_.world_from_session.assign(n_, Se2());
    out_.component.assign(n_, -1);
    out_.parent.assign(n_, -1);
    out_.num_closures.assign(n_, 0);
    out_.num_inliers.assign(n_, 0);
    out_.inlier.assign(closures.size(), false);
    out_.num_ties.assign(n_, 0);
  }

  // Agglomerative placement (see the header): merges the pair of components with the most
  // closures between them until no pair with min_inliers closures is left untried.
  SessionPlacement Run() {
    for (int k = 0; k < n_; ++k) out_.component[k] = k;
    std::vector<int> size(n_, 0);
    for (const PlacementNode& node : nodes_) ++size[node.session];
    MergeByTies(&size);
    std::map<std::pair<int, int>, int> failed_at;  // Component pair -> closures when it failed.
    for (;;) {
      std::map<std::pair<int, int>, int> count;
      for (int k : cross_) {
        const int a = out_.component[SessionOfNode((*closures_)[k].i)];
        const int b = out_.component[SessionOfNode((*closures_)[k].j)];
        if (a != b) ++count[{std::min(a, b), std::max(a, b)}];
      }
      std::pair<int, int> best{-1, -1};
      int best_count = 0;
      for (const auto& [pair, c] : count) {
        const auto f = failed_at.find(pair);
        if (c < options_.min_inliers || (f != failed_at.end() && c <= f->second)) continue;
        if (c > best_count) best = pair, best_count = c;  // Map order: lowest pair wins ties.
      }
      if (best.first < 0) break;
      // The smaller component (fewer nodes) moves onto the larger one.
      const bool first_moves = size[best.first] < size[best.second];
      const int fixed = first_moves ? best.second : best.first;
      const int moving = first_moves ? best.first : best.second;
      if (!Merge(fixed, moving)) {
        failed_at[best] = best_count;
        continue;
      }
      size[fixed] += size[moving];
      for (auto it = failed_at.begin(); it != failed_at.end();) {
        const bool stale = it->first.first == fixed || it->first.second == fixed ||
                           it->first.first == moving || it->first.second == moving;
        it = stale ? failed_at.erase(it) : std::next(it);
      }
    }
    CountPerSession();
    Relabel();
    AnchorAtFirstSession();
    return out_;
  }

 private:
  int SessionOfNode(int k) const { return nodes_[k].session; }

  // Current pose of node k (its session moved by the placement so far).
  Se2 Placed(int k) const {
    return out_.world_from_session[SessionOfNode(k)] * nodes_[k].session_from_node;
  }

  // The ties between components: the pair with most ties (lowest pair on equal counts) is
  // merged, the smaller moving, by the tie hypothesis of lowest MSAC score over those ties;
  // until no two components are tied.
  void MergeByTies(std::vector<int>* size) {
    const double c = options_.inlier_sigma;
    for (;;) {
      std::map<std::pair<int, int>, std::vector<int>> between;
      for (size_t k = 0; k < ties_.size(); ++k) {
        const int a = out_.component[SessionOfNode(ties_[k].i)];
        const int b = out_.component[SessionOfNode(ties_[k].j)];
        if (a != b) between[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int>(k));
      }
      if (between.empty()) return;
      auto best = between.begin();
      for (auto it = between.begin(); it != between.end(); ++it) {
        if (it->second.size() > best->second.size()) best = it;
      }
      const auto [first, second] = best->first;
      const int moving = (*size)[first] < (*size)[second] ? first : second;
      const int fixed = moving == first ? second : first;
      // Per tie: the moving node's pose the tie predicts (fixed end * its measurement), the
      // moving node's current pose, and its information in the moving node's frame.
      std::vector<Se2> predicted, current;
      for (int k : best->second) {
        const PlacementTie& t = ties_[k];
        const bool i_moves = out_.component[SessionOfNode(t.i)] == moving;
        predicted.push_back(i_moves ? Placed(t.j) * t.i_from_j.Inverse()
                                    : Placed(t.i) * t.i_from_j);
        current.push_back(Placed(i_moves ? t.i : t.j));
      }
      const auto error = [&](size_t k, const Se2& world_from_moving) {
        const Se2 e = Between(predicted[k], world_from_moving * current[k]);
        const Eigen::Vector3d v(e.x(), e.y(), e.theta());
        return std::sqrt(std::max(0.0, v.dot(ties_[best->second[k]].information * v)));
      };
      Se2 best_t;
      double best_score = std::numeric_limits<double>::infinity();
      for (size_t h = 0; h < predicted.size(); ++h) {
        const Se2 t = predicted[h] * current[h].Inverse();
        double score = 0.0;
        for (size_t k = 0; k < predicted.size(); ++k)
          score += std::min(std::pow(error(k, t), 2), c * c);
        if (score < best_score) best_score = score, best_t = t;
      }
      std::vector<int> per_other(n_, 0);
      for (int k : best->second) {
        const PlacementTie& t = ties_[k];
        const bool i_moves = out_.component[SessionOfNode(t.i)] == moving;
        ++per_other[SessionOfNode(i_moves ? t.j : t.i)];
      }
      const int parent = static_cast<int>(std::max_element(per_other.begin(), per_other.end()) -
                                          per_other.begin());
      for (int s = 0; s < n_; ++s) {
        if (out_.component[s] != moving) continue;
        out_.world_from_session[s] = best_t * out_.world_from_session[s];
        out_.component[s] = fixed;
        if (s == moving) out_.parent[s] = parent;
      }
      (*size)[fixed] += (*size)[moving];
    }
  }

  // Closures between component `fixed` (a, world frame) and `moving` (b, its current frame).
  Matches MatchesOf(int fixed, int moving) const {
    Matches m;
    for (int k : cross_) {
      const PlacementClosure& cl = (*closures_)[k];
      int mine = cl.i, theirs = cl.j;
      Eigen::Vector2d mine_end_m = cl.end_i_m, theirs_end_m = cl.end_j_m;
      if (out_.component[SessionOfNode(mine)] != moving) {
        std::swap(mine, theirs);
        std::swap(mine_end_m, theirs_end_m);
      }
      if (out_.component[SessionOfNode(mine)] != moving ||
          out_.component[SessionOfNode(theirs)] != fixed) {
        continue;
      }
      const int other = SessionOfNode(theirs);
      m.a.push_back(out_.world_from_session[other] *
                    (nodes_[theirs].session_from_node * theirs_end_m));
      m.b.push_back(out_.world_from_session[SessionOfNode(mine)] *
                    (nodes_[mine].session_from_node * mine_end_m));
      m.scale.push_back(std::max(std::hypot(cl.mean_m, cl.sigma_m), 1e-3));
      m.similarity.push_back(cl.similarity);
      m.closure.push_back(k);
      m.other.push_back(other);
    }
    return m;
  }

  // Registers component `moving` onto `fixed`; true (and merged) when accepted.
  bool Merge(int fixed, int moving) {
    ++out_.num_registrations;
    const Matches m = MatchesOf(fixed, moving);
    const Registration r = Refine(m, Ransac(m, options_, &rng_), options_);
    const int n = static_cast<int>(m.a.size());
    if (r.num_inliers < options_.min_inliers || r.num_inliers < options_.min_inlier_share * n) {
      return false;
    }
    std::vector<int> per_other(n_, 0);
    for (int k = 0; k < n; ++k) {
      if (!r.inlier[k]) continue;
      out_.inlier[m.closure[k]] = true;
      ++per_other[m.other[k]];
    }
    const int parent =
        static_cast<int>(std::max_element(per_other.begin(), per_other.end()) - per_other.begin());
    for (int s = 0; s < n_; ++s) {
      if (out_.component[s] != moving) continue;
      out_.world_from_session[s] = r.world_from_session * out_.world_from_session[s];
      out_.component[s] = fixed;
      if (s == moving) out_.parent[s] = parent;
    }
    return true;
  }

  // Per session: its closures to other sessions of its component, and their inliers; its ties.
  void CountPerSession() {
    for (const PlacementTie& t : ties_) {
      const int a = SessionOfNode(t.i), b = SessionOfNode(t.j);
      if (a == b || out_.component[a] != out_.component[b]) continue;
      ++out_.num_ties[a];
      ++out_.num_ties[b];
    }
    for (int k : cross_) {
      const int a = SessionOfNode((*closures_)[k].i), b = SessionOfNode((*closures_)[k].j);
      if (out_.component[a] != out_.component[b]) continue;
      for (int s : {a, b}) {
        ++out_.num_closures[s];
        out_.num_inliers[s] += out_.inlier[k];
      }
    }
  }

  // Each component's frame becomes the odometry frame of its first (lowest-index) session,
  // whichever session the merges started from: a merged campaign's world frame is its first
  // session's, as a single session's is its odometry frame.
  void AnchorAtFirstSession() {
    std::vector<int> first(n_, -1);  // Per component, its lowest-index session.
    for (int s = 0; s < n_; ++s) {
      if (first[out_.component[s]] < 0) first[out_.component[s]] = s;
    }
    const std::vector<Se2> before = out_.world_from_session;
    for (int s = 0; s < n_; ++s) {
      out_.world_from_session[s] = before[first[out_.component[s]]].Inverse() * before[s];
    }
  }

  // Components ordered by node count (most first; ties by creation order).
  void Relabel() {
    std::vector<int> label(n_, -1);
    int num_components = 0;
    for (int s = 0; s < n_; ++s) {
      if (label[out_.component[s]] < 0) label[out_.component[s]] = num_components++;
    }
    for (int s = 0; s < n_; ++s) out_.component[s] = label[out_.component[s]];
    std::vector<int> size(num_components, 0);
    for (const PlacementNode& node : nodes_) ++size[out_.component[node.session]];
    std::vector<int> order(num_components);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return size[x] > size[y]; });
    std::vector<int> rank(num_components);
    for (int k = 0; k < num_components; ++k) rank[order[k]] = k;
    out_.placed.assign(n_, false);
    for (int s = 0; s < n_; ++s) {
      out_.component[s] = rank[out_.component[s]];
      out_.placed[s] = out_.component[s] == 0;
    }
    out_.num_components = num_components;
  }

  int n_;
  const std::vector<PlacementNode>& nodes_;
  const std::vector<PlacementTie>& ties_;
  const std::vector<PlacementClosure>* closures_ = nullptr;
  const SessionPlacementOptions& options_;
  std::mt19937 rng_;
  std::vector<int> cross_;  // Closures between different sessions.
  SessionPlacement out_;
};

}  // namespace

SessionPlacement PlaceSessions(int num_sessions, const std::vector<PlacementNode>& nodes,
                               const std::vector<PlacementClosure>& closures,
                               const SessionPlacementOptions& options,
                               const std::vector<PlacementTie>& ties) {
  if (num_sessions < 1) throw std::invalid_argument("PlaceSessions: need at least one session");
  return Placer(num_sessions, nodes, closures, options, ties).Run();
}

SessionPlacement PlaceGraphSessions(PoseGraph& graph, int num_sessions,
                                    const std::vector<double>& edge_similarity,
                                    const SessionPlacementOptions& options, int* num_dropped) {
  const size_t n = graph.world_from_node.size();
  const auto session = [&](size_t k) { return graph.session.empty() ? 0 : graph.session[k]; };
  std::vector<PlacementNode> nodes(n);
  for (size_t k = 0; k < n; ++k) nodes[k] = {session(k), graph.world_from_node[k]};
  std::vector<PlacementClosure> closures;
  for (size_t k = 0; k < graph.edges.size(); ++k) {
    const GraphEdge& e = graph.edges[k];
    if (e.type != GraphEdge::Type::kDistance || session(e.i) == session(e.j)) continue;
    const double s = k < edge_similarity.size() ? edge_similarity[k] : 0.0;
    closures.push_back({e.i, e.j, e.distance_m, e.sigma_m, s, e.end_i_m, e.end_j_m});
  }
  std::vector<PlacementTie> ties;  // SE2 edges between sessions (LiDAR loops, ...).
  for (const GraphEdge& e : graph.edges) {
    if (e.type != GraphEdge::Type::kSe2 || session(e.i) == session(e.j)) continue;
    if (e.family == "odometry-gap") continue;  // session_link gap: not a measurement.
    ties.push_back({e.i, e.j, e.i_from_j, e.information});
  }
  const SessionPlacement p = PlaceSessions(num_sessions, nodes, closures, options, ties);
  for (size_t k = 0; k < n; ++k) {
    graph.world_from_node[k] = p.world_from_session[session(k)] * graph.world_from_node[k];
  }
  std::vector<GraphEdge> kept;
  int dropped = 0;
  for (GraphEdge& e : graph.edges) {
    const bool apart = p.component[session(e.i)] != p.component[session(e.j)];
    if (apart && e.type == GraphEdge::Type::kDistance) {
      ++dropped;
    } else {
      kept.push_back(std::move(e));
    }
  }
  graph.edges = std::move(kept);
  graph.fixed_nodes = GaugeNodes(graph, num_sessions);
  if (num_dropped != nullptr) *num_dropped = dropped;
  return p;
}

}  // namespace rs
