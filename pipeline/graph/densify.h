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
// odometry pose not within tolerance_s of a node time. Each node k has a correction
// C_k = world_from_node(k) * odom_from_robot(t_k)^-1. A pose at t between nodes a and b of its
// session is
//   world_from_robot(t) = Interpolate(C_a, C_b, (t - t_a) / (t_b - t_a)) * odom_from_robot(t),
// continuous and through every node; before a session's first node or after its last, the
// nearest node's correction carries the odometry. Odometry poses of a session without nodes are
// left out (SessionOf on `segment_starts_s`). Without closures the result is the odometry
// (rigidly moved per session). Node odometry poses are interpolated (InterpolateAt).
Trajectory DensifyByOdometry(const Trajectory& nodes, const Trajectory& odometry,
                             const std::vector<double>& segment_starts_s,
                             double tolerance_s = 1e-6);

}  // namespace rs
