#include "pipeline/graph/densify.h"

#include <algorithm>
#include <optional>

#include "pipeline/core/trajectory.h"

namespace rs {

namespace {

// The node that carries odometry time t_s in session `session`: the last node at or before
// t_s of that session, else its first node after t_s; -1 when the session has none.
int CarrierNode(const Trajectory& nodes, const std::vector<int>& node_session, int session,
                double t_s) {
  const auto after = std::upper_bound(nodes.begin(), nodes.end(), t_s,
                                      [](double t, const StampedPose& p) { return t < p.t_s; });
  const int next = static_cast<int>(after - nodes.begin());
  if (next > 0 && node_session[next - 1] == session) return next - 1;
  if (next < static_cast<int>(nodes.size()) && node_session[next] == session) return next;
  return -1;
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
    const int k = CarrierNode(nodes, node_session, SessionOf(segment_starts_s, p.t_s), p.t_s);
    if (k < 0 || !odom_from_node[k]) continue;
    out.push_back(
        {p.t_s, nodes[k].world_from_robot * Between(*odom_from_node[k], p.world_from_robot)});
  }
  while (next_node < nodes.size()) out.push_back(nodes[next_node++]);
  return out;
}

}  // namespace rs
