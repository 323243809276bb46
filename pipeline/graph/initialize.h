// Initial guesses for a 2D pose graph that do not depend on the given estimates, for graphs
// whose given guess (e.g. composed odometry) lies in the basin of a poor local minimum.
// Only SE2 edges are used; distance edges carry no orientation. Nodes that no SE2 path joins to
// a fixed node keep their given estimates.
#pragma once

#include <vector>

#include "pipeline/core/se2.h"
#include "pipeline/graph/pose_graph.h"

namespace rs {

// Spanning-tree guess (as g2o's initial guess): a breadth-first tree over SE2 edges from the
// fixed nodes (fewest edges from a fixed node; ties by edge order), composing each tree edge's
// measurement. Fixed nodes keep their estimates.
std::vector<Se2> SpanningTreeGuess(const PoseGraph& graph);

// Orientation-first guess (LAGO; Carlone, Aragues, Castellanos, Bona, "A fast and accurate
// approximation for planar pose graph optimization", IJRR 2014):
//  1. headings: the spanning tree fixes each edge's 2*pi winding k_ij; then the linear
//     least-squares problem min sum w_ij (theta_j - theta_i - (dtheta_ij + 2 pi k_ij))^2,
//     w_ij = 1 / Cov_theta,theta of the edge (Eq. 12-14 of the paper);
//  2. positions: with headings fixed, t_j - t_i = R(theta_i) t_ij is linear in the positions;
//     weighted by the edge's marginal translation information rotated into the world frame.
// Both are sparse symmetric positive-definite solves (Eigen simplicial LDL^T).
std::vector<Se2> OrientationFirstGuess(const PoseGraph& graph);

}  // namespace rs
