#include "pipeline/graph/graph_builder.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <utility>

#include "pipeline/core/error.h"
#include "pipeline/core/trajectory.h"

namespace rs {

Eigen::Matrix3d OdometryRandomWalk::Information(double path_m, double turn_rad) const {
  const double var_xy = xy_m_per_sqrt_m * xy_m_per_sqrt_m * path_m + xy_floor_m * xy_floor_m;
  const double var_theta = theta_rad_per_sqrt_m * theta_rad_per_sqrt_m * path_m +
                           theta_rad_per_sqrt_rad * theta_rad_per_sqrt_rad * turn_rad +
                           theta_floor_rad * theta_floor_rad;
  return Eigen::Vector3d(1.0 / var_xy, 1.0 / var_xy, 1.0 / var_theta).asDiagonal();
}

void OdometryRandomWalk::Visit(FieldVisitor& v) {
  v.Field("xy_m_per_sqrt_m", &xy_m_per_sqrt_m,
          "translation random walk: sigma_xy^2 grows by this^2 per m of path (m/sqrt(m))");
  v.Field("xy_floor_m", &xy_floor_m, "translation sigma added to every step (m)");
  v.Field("theta_rad_per_sqrt_m", &theta_rad_per_sqrt_m,
          "heading random walk per path length (rad/sqrt(m))");
  v.Field("theta_rad_per_sqrt_rad", &theta_rad_per_sqrt_rad,
          "heading random walk per accumulated turn (rad/sqrt(rad))");
  v.Field("theta_floor_rad", &theta_floor_rad, "heading sigma added to every step (rad)");
}

void OdometryRandomWalk::Check() const {
  Require(xy_m_per_sqrt_m >= 0.0, "odometry_random_walk.xy_m_per_sqrt_m", "must be >= 0");
  Require(xy_floor_m > 0.0, "odometry_random_walk.xy_floor_m", "must be > 0");
  Require(theta_rad_per_sqrt_m >= 0.0, "odometry_random_walk.theta_rad_per_sqrt_m", "must be >= 0");
  Require(theta_rad_per_sqrt_rad >= 0.0, "odometry_random_walk.theta_rad_per_sqrt_rad",
          "must be >= 0");
  Require(theta_floor_rad > 0.0, "odometry_random_walk.theta_floor_rad", "must be > 0");
}

void GraphOptions::Visit(FieldVisitor& v) {
  v.Field("node_spacing_m", &node_spacing_m, "travelled path between odometry nodes (m)");
  v.Field("node_spacing_rad", &node_spacing_rad, "accumulated turn between odometry nodes (rad)");
  v.Field("node_spacing_s", &node_spacing_s, "time between odometry nodes (s)");
  v.Field("node_time_tolerance_s", &node_time_tolerance_s,
          "constraint times closer than this share a node (s)");
  v.Field("distance_ends", &distance_ends,
          "distance constraint ends: nodes (each end a node) | anchored (on the nearest "
          "odometry node by the odometry's lever arm)");
  v.Field("odometry_edges", &odometry_edges,
          "all: between all consecutive nodes; gaps: only where SE2 constraints do not link them");
  VisitGroup(v, "odometry_random_walk",
             "odometry edge covariance: translation and heading random walks along the path",
             &odometry_random_walk);
  v.Field("session_link", &session_link,
          "link between consecutive sessions (segment starts): none = each session free, no "
          "invented edge; gap = weak odometry-gap edge");
  v.Field("segment_gap_sigma_xy_m", &segment_gap_sigma_xy_m,
          "session_link gap: edge across a segment start (unmeasured motion), translation std (m)");
  v.Field("segment_gap_sigma_theta_rad", &segment_gap_sigma_theta_rad,
          "... and rotation std (rad)");
}

void GraphOptions::Check() const {
  Require(node_spacing_m > 0.0, "node_spacing_m", "must be > 0");
  Require(node_spacing_rad > 0.0, "node_spacing_rad", "must be > 0");
  Require(node_spacing_s > 0.0, "node_spacing_s", "must be > 0");
  Require(node_time_tolerance_s >= 0.0 && node_time_tolerance_s < 1.0, "node_time_tolerance_s",
          "must be in [0, 1)");
  Require(distance_ends == "nodes" || distance_ends == "anchored", "distance_ends",
          "must be 'nodes' or 'anchored'");
  Require(odometry_edges == "all" || odometry_edges == "gaps", "odometry_edges",
          "must be 'all' or 'gaps'");
  odometry_random_walk.Check();
  Require(session_link == "none" || session_link == "gap", "session_link",
          "must be 'none' or 'gap'");
  Require(segment_gap_sigma_xy_m > 0.0, "segment_gap_sigma_xy_m", "must be > 0");
  Require(segment_gap_sigma_theta_rad > 0.0, "segment_gap_sigma_theta_rad", "must be > 0");
}

namespace {

// Pose at t_s from the odometry; clamped to the ends (callers check the span).
Se2 OdometryAt(const Trajectory& odometry, double t_s) {
  if (t_s <= odometry.front().t_s) return odometry.front().world_from_robot;
  if (t_s >= odometry.back().t_s) return odometry.back().world_from_robot;
  return *InterpolateAt(odometry, t_s);
}

Se2 InitialAt(const Trajectory& initial, const Trajectory& odometry, double t_s) {
  if (t_s < initial.front().t_s) {
    const double t0 = initial.front().t_s;
    return initial.front().world_from_robot *
           Between(OdometryAt(odometry, t0), OdometryAt(odometry, t_s));
  }
  if (t_s > initial.back().t_s) {
    const double t1 = initial.back().t_s;
    return initial.back().world_from_robot *
           Between(OdometryAt(odometry, t1), OdometryAt(odometry, t_s));
  }
  return *InterpolateAt(initial, t_s);
}

bool IsPsd(const Eigen::Matrix3d& m) {
  if (!m.allFinite() || (m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + m.norm())) {
    return false;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  return eig.eigenvalues().minCoeff() >= -1e-9 * (1.0 + m.norm());
}

// Index of the node whose time is within tolerance of t_s (the nearest one).
int NodeOf(const std::vector<double>& times, double t_s) {
  auto it = std::lower_bound(times.begin(), times.end(), t_s);
  int best = -1;
  double best_dt = 0.0;
  for (auto c : {it, it == times.begin() ? it : it - 1}) {
    if (c == times.end()) continue;
    const double dt = std::abs(*c - t_s);
    if (best < 0 || dt < best_dt) {
      best = static_cast<int>(c - times.begin());
      best_dt = dt;
    }
  }
  return best;
}

// Union-find root with path halving.
int Root(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

}  // namespace

std::vector<int> SessionComponents(const PoseGraph& graph, int num_sessions) {
  const size_t n = graph.world_from_node.size();
  const auto session = [&](int k) { return graph.session.empty() ? 0 : graph.session[k]; };
  std::vector<int> parent(std::max(num_sessions, 1));
  for (size_t s = 0; s < parent.size(); ++s) parent[s] = static_cast<int>(s);
  for (const GraphEdge& e : graph.edges) {
    parent[Root(parent, session(e.i))] = Root(parent, session(e.j));
  }
  std::vector<int> label(parent.size(), -1), out(n, 0);
  int next = 0;
  for (size_t k = 0; k < n; ++k) {
    const int r = Root(parent, session(static_cast<int>(k)));
    if (label[r] < 0) label[r] = next++;
    out[k] = label[r];
  }
  return out;
}

std::vector<int> GaugeNodes(const PoseGraph& graph, int num_sessions) {
  const std::vector<int> component = SessionComponents(graph, num_sessions);
  std::vector<int> fixed;
  for (size_t k = 0; k < component.size(); ++k) {
    if (component[k] == static_cast<int>(fixed.size())) fixed.push_back(static_cast<int>(k));
  }
  return fixed;
}

namespace {

// Every constraint endpoint time, validated against the odometry span (and never between two
// sessions, where no odometry pose can be interpolated) and clamped into it, sorted; SE2
// informations must be PSD.
std::vector<double> ConstraintTimes(const std::vector<ConstraintFile>& files,
                                    const Trajectory& odometry,
                                    const std::vector<double>& segment_starts_s, double tol,
                                    bool distance_ends) {
  const double t_first = odometry.front().t_s, t_last = odometry.back().t_s;
  std::vector<double> times;
  for (const ConstraintFile& f : files) {
    for (size_t k = 0; k < f.constraints.size(); ++k) {
      const Constraint& c = f.constraints[k];
      const std::string where = "constraints[" + std::to_string(k) + "]";
      for (double t : {c.t_i_s, c.t_j_s}) {
        if (!(t >= t_first - tol && t <= t_last + tol)) {
          char msg[256];
          std::snprintf(msg, sizeof(msg),
                        ": time %.6f s is outside the odometry time span [%.6f, %.6f] s", t,
                        t_first, t_last);
          throw InputError(f.path, 0, where + msg);
        }
        if (BetweenSessions(odometry, segment_starts_s, t, tol)) {
          char msg[256];
          std::snprintf(msg, sizeof(msg),
                        ": time %.6f s falls between two sessions (after the last odometry pose "
                        "of session %d, before the first of the next)",
                        t, SessionOf(segment_starts_s, t));
          throw InputError(f.path, 0, where + msg);
        }
        if (distance_ends || c.type == Constraint::Type::kSe2) {
          times.push_back(std::clamp(t, t_first, t_last));
        }
      }
      if (c.type == Constraint::Type::kSe2 && !IsPsd(c.information)) {
        throw InputError(f.path, 0, where + ".information: not symmetric positive semi-definite");
      }
    }
  }
  std::sort(times.begin(), times.end());
  return times;
}

// Accumulated absolute heading change along the odometry (rad), per pose.
std::vector<double> CumulativeTurn(const Trajectory& odometry) {
  std::vector<double> turn_rad(odometry.size(), 0.0);
  for (size_t k = 1; k < odometry.size(); ++k) {
    turn_rad[k] =
        turn_rad[k - 1] + std::abs(NormalizeAngle(odometry[k].world_from_robot.theta() -
                                                  odometry[k - 1].world_from_robot.theta()));
  }
  return turn_rad;
}

// Node times: constraint times plus subsampled odometry poses (spacing counted from the
// previous node of either kind). `num_constraint_nodes`: nodes that carry a constraint end.
std::vector<double> NodeTimes(const Trajectory& odometry, const std::vector<double>& path_m,
                              const std::vector<double>& turn_rad,
                              const std::vector<double>& constraint_times,
                              const GraphOptions& options, double tol, int* num_constraint_nodes) {
  std::vector<double> times;
  std::set<double> constraint_nodes;
  double last_path = 0.0, last_turn = 0.0;
  auto add_node = [&](double t, bool is_constraint) {
    if (!times.empty() && t - times.back() <= tol) {
      if (is_constraint) constraint_nodes.insert(times.back());
      return;
    }
    times.push_back(t);
    if (is_constraint) constraint_nodes.insert(t);
    last_path = InterpolateScalar(odometry, path_m, t);
    last_turn = InterpolateScalar(odometry, turn_rad, t);
  };
  size_t next_c = 0;
  for (size_t k = 0; k < odometry.size(); ++k) {
    const double t = odometry[k].t_s;
    while (next_c < constraint_times.size() && constraint_times[next_c] <= t + tol) {
      add_node(constraint_times[next_c++], true);
    }
    const bool ends = k == 0 || k + 1 == odometry.size();
    if (ends || times.empty() || path_m[k] - last_path >= options.node_spacing_m ||
        turn_rad[k] - last_turn >= options.node_spacing_rad ||
        t - times.back() >= options.node_spacing_s) {
      add_node(t, false);
    }
  }
  *num_constraint_nodes = static_cast<int>(constraint_nodes.size());
  return times;
}

// The odometry with its cumulative path and turn, for placing nodes and anchoring ends.
struct PathOdometry {
  const Trajectory& odometry;
  const std::vector<double>& path_m;
  const std::vector<double>& turn_rad;
  const std::vector<double>& segment_starts_s;
};

// A distance constraint end on a node: the node, the end's position in the node's frame (by
// the odometry between them) and the path between them (m).
struct Anchor {
  int node = -1;
  Eigen::Vector2d lever_m = Eigen::Vector2d::Zero();
  double path_m = 0.0;
};

// distance_ends "anchored": the end at t_s on the node of its session nearest in time among
// the two that bracket it, if it lies within node_spacing_m of path and node_spacing_rad of
// turn; node -1 when there is none.
Anchor AnchorEnd(const std::vector<double>& times, const PathOdometry& odo, double t_s,
                 const GraphOptions& options) {
  const auto after = std::upper_bound(times.begin(), times.end(), t_s);
  const int hi = static_cast<int>(after - times.begin());
  const int session = SessionOf(odo.segment_starts_s, t_s);
  Anchor best;
  double best_dt = 0.0;
  for (int k : {hi - 1, hi}) {
    if (k < 0 || k >= static_cast<int>(times.size())) continue;
    if (SessionOf(odo.segment_starts_s, times[k]) != session) continue;
    const double dt = std::abs(times[k] - t_s);
    if (best.node >= 0 && dt >= best_dt) continue;
    const double path = std::abs(InterpolateScalar(odo.odometry, odo.path_m, t_s) -
                                 InterpolateScalar(odo.odometry, odo.path_m, times[k]));
    const double turn = std::abs(InterpolateScalar(odo.odometry, odo.turn_rad, t_s) -
                                 InterpolateScalar(odo.odometry, odo.turn_rad, times[k]));
    if (path > options.node_spacing_m || turn > options.node_spacing_rad) continue;
    best.node = k;
    best.path_m = path;
    best_dt = dt;
  }
  if (best.node >= 0) {
    best.lever_m =
        Between(OdometryAt(odo.odometry, times[best.node]), OdometryAt(odo.odometry, t_s))
            .translation();
  }
  return best;
}

// distance_ends "anchored": the distance constraint ends that no node can anchor (AnchorEnd).
std::vector<double> UnanchoredEnds(const std::vector<ConstraintFile>& files,
                                   const std::vector<double>& times, const PathOdometry& odo,
                                   const GraphOptions& options) {
  const double t_first = odo.odometry.front().t_s, t_last = odo.odometry.back().t_s;
  std::vector<double> out;
  for (const ConstraintFile& f : files) {
    for (const Constraint& c : f.constraints) {
      if (c.type != Constraint::Type::kDistance) continue;
      for (double t : {c.t_i_s, c.t_j_s}) {
        const double tc = std::clamp(t, t_first, t_last);
        if (AnchorEnd(times, odo, tc, options).node < 0) out.push_back(tc);
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A distance edge's ends anchored to nodes (distance_ends "anchored"): the nodes, the lever
// arms, and the closure's sigma grown by their translation random walk (variance
// xy_m_per_sqrt_m^2 per m of path on each side). False when an end has no anchor.
bool AnchorEdge(const Constraint& c, double t_first, double t_last, const PathOdometry& odo,
                const std::vector<double>& times, const GraphOptions& options, double tol,
                GraphEdge* e, BuildInfo* bi) {
  const Anchor a = AnchorEnd(times, odo, std::clamp(c.t_i_s, t_first, t_last), options);
  const Anchor b = AnchorEnd(times, odo, std::clamp(c.t_j_s, t_first, t_last), options);
  if (a.node < 0 || b.node < 0) return false;
  e->i = a.node;
  e->j = b.node;
  e->end_i_m = a.lever_m;
  e->end_j_m = b.lever_m;
  const double q = options.odometry_random_walk.xy_m_per_sqrt_m;
  e->sigma_m = std::sqrt(c.sigma_m * c.sigma_m + q * q * (a.path_m + b.path_m));
  bi->num_anchored_ends +=
      (std::abs(times[a.node] - c.t_i_s) > tol) + (std::abs(times[b.node] - c.t_j_s) > tol);
  return true;
}

// The constraint families' edges (SE2 and distance) on the nodes; `linked` gets the SE2-linked
// node pairs (lower, higher) and `se2_nodes` their nodes. `odo` non-null: the distance ends
// are anchored (distance_ends "anchored").
void AddConstraintEdges(const std::vector<ConstraintFile>& files, double t_first, double t_last,
                        const PathOdometry* odo, const GraphOptions& options, double tol,
                        PoseGraph* graph, std::set<std::pair<int, int>>* linked,
                        std::set<int>* se2_nodes, BuildInfo* bi) {
  int constraint_index = 0;
  for (const ConstraintFile& f : files) {
    for (const Constraint& c : f.constraints) {
      GraphEdge e;
      e.constraint_index = constraint_index++;
      e.i = NodeOf(graph->times_s, std::clamp(c.t_i_s, t_first, t_last));
      e.j = NodeOf(graph->times_s, std::clamp(c.t_j_s, t_first, t_last));
      e.sigma_m = c.sigma_m;
      if (odo != nullptr && c.type == Constraint::Type::kDistance &&
          !AnchorEdge(c, t_first, t_last, *odo, graph->times_s, options, tol, &e, bi)) {
        throw std::logic_error("AddConstraintEdges: a distance end without an anchor");
      }
      if (e.i == e.j) {
        ++bi->num_skipped_same_node;
        continue;
      }
      e.family = c.source.empty() ? "unnamed" : c.source;
      if (c.type == Constraint::Type::kSe2) {
        e.type = GraphEdge::Type::kSe2;
        e.i_from_j = c.i_from_j;
        e.information = c.information;
        linked->insert({std::min(e.i, e.j), std::max(e.i, e.j)});
        se2_nodes->insert(e.i);
        se2_nodes->insert(e.j);
        ++bi->num_se2_edges;
      } else {
        e.type = GraphEdge::Type::kDistance;
        e.distance_m = c.distance_m;
        e.form = c.form;
        ++bi->num_distance_edges;
      }
      graph->edges.push_back(e);
    }
  }
}

// odometry_edges "gaps": true when SE2 constraints already link nodes k and k + 1, directly or
// as the closing end of a parallel path.
bool LinkedBySe2(int k, const std::set<std::pair<int, int>>& linked,
                 const std::vector<int>& s_nodes) {
  if (linked.count({k, k + 1})) return true;
  // Enclosing SE2 endpoints s <= k < k + 1 <= s'.
  auto hi = std::lower_bound(s_nodes.begin(), s_nodes.end(), k + 1);
  auto lo = std::upper_bound(s_nodes.begin(), s_nodes.end(), k);
  if (hi == s_nodes.end() || lo == s_nodes.begin()) return false;
  const int s = *(lo - 1), s_next = *hi;
  return linked.count({s, s_next}) && s_next == k + 1;  // Would close a parallel path.
}

// Odometry edges between consecutive nodes; across a session start (segment start) a weak
// odometry-gap edge (session_link gap) or none.
void AddOdometryEdges(const Trajectory& odometry, const std::vector<double>& path_m,
                      const std::vector<double>& turn_rad,
                      const std::set<std::pair<int, int>>& linked, const std::set<int>& se2_nodes,
                      const GraphOptions& options, PoseGraph* graph, BuildInfo* bi) {
  const std::vector<double>& times = graph->times_s;
  const bool gaps = options.odometry_edges == "gaps";
  const std::vector<int> s_nodes(se2_nodes.begin(), se2_nodes.end());
  for (int k = 0; k + 1 < static_cast<int>(times.size()); ++k) {
    if (gaps && LinkedBySe2(k, linked, s_nodes)) continue;
    GraphEdge e;
    e.type = GraphEdge::Type::kSe2;
    e.i = k;
    e.j = k + 1;
    e.family = "odometry";
    e.i_from_j = Between(OdometryAt(odometry, times[k]), OdometryAt(odometry, times[k + 1]));
    // Nodes k and k + 1 in different sessions (a session start s with times[k] < s <=
    // times[k + 1]): the motion was not measured.
    if (!graph->session.empty() && graph->session[k] != graph->session[k + 1]) {
      if (options.session_link == "none") continue;  // No invented edge between sessions.
      e.family = "odometry-gap";
      const double s_xy = options.segment_gap_sigma_xy_m;
      const double s_th = options.segment_gap_sigma_theta_rad;
      e.information =
          Eigen::Vector3d(1 / (s_xy * s_xy), 1 / (s_xy * s_xy), 1 / (s_th * s_th)).asDiagonal();
      ++bi->num_segment_gap_edges;
    } else {
      const double d = InterpolateScalar(odometry, path_m, times[k + 1]) -
                       InterpolateScalar(odometry, path_m, times[k]);
      const double r = InterpolateScalar(odometry, turn_rad, times[k + 1]) -
                       InterpolateScalar(odometry, turn_rad, times[k]);
      e.information = options.odometry_random_walk.Information(d, r);
    }
    graph->edges.push_back(e);
    ++bi->num_odometry_edges;
  }
}

}  // namespace

PoseGraph BuildPoseGraph(const Trajectory& odometry, const std::string& odometry_path,
                         const std::vector<ConstraintFile>& files, const Trajectory* initial,
                         const GraphOptions& options, BuildInfo* info,
                         const std::vector<double>& segment_starts_s) {
  if (odometry.size() < 2) throw InputError(odometry_path, 0, "poses: need at least 2");
  if (!IsTimeSorted(odometry)) throw InputError(odometry_path, 0, "poses: times not increasing");
  if (initial != nullptr && initial->empty()) {
    throw InputError("initial trajectory", 0, "poses: empty");
  }
  const double t_first = odometry.front().t_s, t_last = odometry.back().t_s;
  const double tol = std::max(options.node_time_tolerance_s, 1e-9);
  const bool anchored = options.distance_ends == "anchored";
  std::vector<double> constraint_times =
      ConstraintTimes(files, odometry, segment_starts_s, tol, !anchored);
  const std::vector<double> path_m = CumulativeDistance(odometry);
  const std::vector<double> turn_rad = CumulativeTurn(odometry);
  const PathOdometry odo{odometry, path_m, turn_rad, segment_starts_s};

  BuildInfo bi;
  PoseGraph graph;
  graph.times_s = NodeTimes(odometry, path_m, turn_rad, constraint_times, options, tol,
                            &bi.num_constraint_nodes);
  // Anchored ends without a node near enough become nodes, until every end has one (the set
  // of such ends only grows, so this ends; in practice after one round, at session ends).
  for (std::vector<double> unanchored; anchored;) {
    unanchored = UnanchoredEnds(files, graph.times_s, odo, options);
    if (unanchored.empty()) break;
    constraint_times.insert(constraint_times.end(), unanchored.begin(), unanchored.end());
    std::sort(constraint_times.begin(), constraint_times.end());
    graph.times_s = NodeTimes(odometry, path_m, turn_rad, constraint_times, options, tol,
                              &bi.num_constraint_nodes);
  }
  const int num_sessions = static_cast<int>(segment_starts_s.size()) + 1;
  if (num_sessions > 1) {
    for (double t : graph.times_s) graph.session.push_back(SessionOf(segment_starts_s, t));
  }
  for (double t : graph.times_s) {
    graph.world_from_node.push_back(initial ? InitialAt(*initial, odometry, t)
                                            : OdometryAt(odometry, t));
  }
  bi.num_nodes = static_cast<int>(graph.times_s.size());

  std::set<std::pair<int, int>> linked;  // SE2-linked node pairs (lower, higher).
  std::set<int> se2_nodes;
  AddConstraintEdges(files, t_first, t_last, anchored ? &odo : nullptr, options, tol, &graph,
                     &linked, &se2_nodes, &bi);
  AddOdometryEdges(odometry, path_m, turn_rad, linked, se2_nodes, options, &graph, &bi);
  bi.num_sessions = num_sessions;
  graph.fixed_nodes = GaugeNodes(graph, num_sessions);
  if (info) *info = bi;
  return graph;
}

}  // namespace rs
