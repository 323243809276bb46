#include "pipeline/graph/densify.h"

#include <algorithm>
#include <optional>
#include <utility>

#include "pipeline/core/trajectory.h"

namespace rs {

namespace {

// The nodes that bracket odometry time t_s in session `session`: the last node at or before
// t_s and the first one after it, each -1 when the session has none on that side.
std::pair<int, int> BracketNodes(const Trajectory& nodes, const std::vector<int>& node_session,
                                 int session, double t_s) {
  const auto after = std::upper_bound(nodes.begin(), nodes.end(), t_s,
                                      [](double t, const StampedPose& p) { return t < p.t_s; });
  const int next = static_cast<int>(after - nodes.begin());
  const int before = next > 0 && node_session[next - 1] == session ? next - 1 : -1;
  const int later =
      next < static_cast<int>(nodes.size()) && node_session[next] == session ? next : -1;
  return {before, later};
}

// world_from_robot at odometry pose p carried by node k: the node composed with the odometry
// increment from it.
Se2 Carried(const StampedPose& node, const Se2& odom_from_node, const Se2& odom_from_robot) {
  return node.world_from_robot * Between(odom_from_node, odom_from_robot);
}

}  // namespace

Trajectory DensifyByOdometry(const Trajectory& nodes, const Trajectory& odometry,
                             const std::vector<double>& segment_starts_s, double tolerance_s) {
  std::vector<int> node_session;
  std::vector<std::optional<Se2>> odom_from_node;
  for (const StampedPose& n : nodes) {
    node_session.push_back(SessionOf(segment_starts_s, n.t_s));
    odom_from_node.push_back(InterpolateAt(odometry, n.t_s));
  }
  Trajectory out;
  out.reserve(nodes.size() + odometry.size());
  size_t next_node = 0;
  for (const StampedPose& p : odometry) {
    while (next_node < nodes.size() && nodes[next_node].t_s < p.t_s - tolerance_s) {
      out.push_back(nodes[next_node++]);
    }
    if (next_node < nodes.size() && nodes[next_node].t_s <= p.t_s + tolerance_s) continue;
    auto [a, b] = BracketNodes(nodes, node_session, SessionOf(segment_starts_s, p.t_s), p.t_s);
    if (a >= 0 && !odom_from_node[a]) a = -1;
    if (b >= 0 && !odom_from_node[b]) b = -1;
    if (a < 0 && b < 0) continue;
    if (a < 0 || b < 0) {
      const int k = a >= 0 ? a : b;
      out.push_back({p.t_s, Carried(nodes[k], *odom_from_node[k], p.world_from_robot)});
      continue;
    }
    // Between two nodes: the node's correction world_from_odom = world_from_node *
    // odom_from_node^-1 interpolated (at constant velocity, Interpolate) from the earlier node's to
    // the later one's, so the dense trajectory is continuous and passes through every node.
    const Se2 world_from_odom_a = nodes[a].world_from_robot * odom_from_node[a]->Inverse();
    const Se2 world_from_odom_b = nodes[b].world_from_robot * odom_from_node[b]->Inverse();
    const double alpha = (p.t_s - nodes[a].t_s) / (nodes[b].t_s - nodes[a].t_s);
    out.push_back(
        {p.t_s, Interpolate(world_from_odom_a, world_from_odom_b, alpha) * p.world_from_robot});
  }
  while (next_node < nodes.size()) out.push_back(nodes[next_node++]);
  return out;
}

}  // namespace rs
