// The optimized trajectory at every odometry pose (issue 10). The pose graph has nodes every
// ~1 m (graph.node_spacing_*) and at constraint times; the odometry has every pose. Writing only
// the nodes makes the estimate and the odometry two differently sampled curves whose errors
// are not comparable: a run without closures (the odometry itself) scored differently at its
// nodes than at its odometry poses (the robot runs of docs/results.md).
#pragma once

#include <vector>

#include "pipeline/core/types.h"

namespace rs {

// `nodes` (the optimized node poses, by time) densified by `odometry`: every node, and every
// odometry pose not within tolerance_s of a node time. A pose at t after node a is carried by
// the odometry increment from it,
//   carried(t) = world_from_node(a) * odom_from_robot(t_a)^-1 * odom_from_robot(t),
// and where a later node b of the same session exists, the misclosure
// E = carried(t_b)^-1 * world_from_node(b) is spread linearly in time:
//   world_from_robot(t) = carried(t) * Interpolate(I, E, (t - t_a) / (t_b - t_a)),
// so the result is continuous and passes through every node. Before a session's first node
// the pose is carried backwards from it; odometry poses of a session without nodes are left
// out (SessionOf on `segment_starts_s`). Without closures the result is the odometry (rigidly
// moved per session). Node odometry poses are interpolated (InterpolateAt).
Trajectory DensifyByOdometry(const Trajectory& nodes, const Trajectory& odometry,
                             const std::vector<double>& segment_starts_s,
                             double tolerance_s = 1e-6);

}  // namespace rs
