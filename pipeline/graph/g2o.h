// g2o text format for 2D pose graphs (docs/formats.md, "g2o pose graph").
//   VERTEX_SE2 id x_m y_m theta_rad
//   EDGE_SE2 id_i id_j dx_m dy_m dtheta_rad I11 I12 I13 I22 I23 I33   (upper-triangular info)
//   EDGE_SE2_DISTANCE id_i id_j distance_m information_1_per_m2       (radioslam extension:
//       a radio loop closure; stock g2o does not know this tag and drops these edges),
//       optionally + end_i_x_m end_i_y_m end_j_x_m end_j_y_m (GraphEdge::end_i_m, end_j_m)
//   FIX id
// Lines starting with '#' and blank lines are comments.
#pragma once

#include <string>

#include "pipeline/graph/pose_graph.h"

namespace rs {

// Reads a g2o file. Nodes are ordered by vertex id and graph.times_s holds the ids. Vertices
// without VERTEX_SE2 (e.g. manhattan.g2o, which has edges only) are initialized by composing
// an edge from the nearest lower id that already has an estimate (the odometry chain).
// Without FIX lines the lowest id is fixed. Malformed lines throw InputError(path, line, ...).
// Edge families: "g2o" (EDGE_SE2) and "g2o-distance" (EDGE_SE2_DISTANCE).
PoseGraph ReadG2o(const std::string& path);

enum class G2oIds { kNodeIndex, kTimes };

// Writes the graph (current estimates as VERTEX_SE2) atomically. Vertex ids are node indices,
// or with G2oIds::kTimes the integer graph.times_s (the ids of a graph read by ReadG2o).
// `comment` (may be empty) becomes '#' lines after the header.
void WriteG2o(const std::string& path, const PoseGraph& graph, G2oIds ids = G2oIds::kNodeIndex,
              const std::string& comment = "");

}  // namespace rs
