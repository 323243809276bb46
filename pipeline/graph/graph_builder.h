// Builds the pipeline's pose graph from odometry and constraint files (rs-optimize in
// docs/architecture.md; the constraints format in docs/formats.md). Nodes are identified by
// time:
//   * every constraint endpoint time (t_i_s, t_j_s), merged within node_time_tolerance_s
//     (with distance_ends "anchored" only those of SE2 constraints, and the distance ends
//     that have no odometry node near enough to be anchored to);
//   * odometry poses subsampled whenever the robot travelled spacing_m, turned spacing_rad
//     (accumulated |dtheta|) or spacing_s elapsed since the previous node; the first and last
//     odometry poses are always nodes.
// Odometry edges link consecutive nodes with the relative pose of the (interpolated) odometry
// and a random-walk covariance (OdometryRandomWalk).
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"
#include "pipeline/graph/pose_graph.h"
#include "pipeline/io/formats.h"

namespace rs {

// Odometry edge covariance over a step with travelled path d (m) and accumulated absolute
// heading change r (rad), as independent random walks (variances add along the path, so
// splitting a step into two leaves the total almost unchanged); config key
// graph.odometry_random_walk (not lidar_odometry.fallback_odometry_noise, whose standard
// deviations grow linearly with one keyframe step's motion: FallbackOdometryNoise):
//   sigma_xy^2    = xy_m_per_sqrt_m^2 * d + xy_floor_m^2                 (x and y, robot frame i)
//   sigma_theta^2 = theta_rad_per_sqrt_m^2 * d + theta_rad_per_sqrt_rad^2 * r + theta_floor_rad^2
struct OdometryRandomWalk {
  double xy_m_per_sqrt_m = 0.05;         // m / sqrt(m)
  double xy_floor_m = 0.01;              // m
  double theta_rad_per_sqrt_m = 0.01;    // rad / sqrt(m)
  double theta_rad_per_sqrt_rad = 0.05;  // rad / sqrt(rad)
  double theta_floor_rad = 0.002;        // rad

  // Information (inverse covariance) of a step.
  Eigen::Matrix3d Information(double path_m, double turn_rad) const;
  void Visit(FieldVisitor& v);
  void Check() const;
};

struct GraphOptions {
  double node_spacing_m = 1.0;          // m of travelled path between odometry nodes
  double node_spacing_rad = 0.3;        // rad of accumulated turning between odometry nodes
  double node_spacing_s = 10.0;         // s between odometry nodes
  double node_time_tolerance_s = 1e-6;  // constraint times closer than this share a node (s)
  // Where the ends of distance constraints (radio closures) go. "nodes": every end time is a
  // node. "anchored": an end is attached to the nearest odometry node of its session (within
  // node_spacing_m of path and node_spacing_rad of turn) by a lever arm, the odometry's
  // relative position from the node to the end (GraphEdge::end_i_m), and the closure's
  // variance grows by the lever arms' translation random walk (odometry_random_walk); an end
  // with no such node gets its own. The graph then grows with the path, not with the
  // closures' ends (issue 15), and the trajectory between nodes is the odometry moved by the
  // nodes' corrections (densify.h).
  std::string distance_ends = "nodes";
  // "all": odometry edges between all consecutive nodes. "gaps": only where the SE2
  // constraints do not already link the nodes (see BuildPoseGraph).
  std::string odometry_edges = "all";
  OdometryRandomWalk odometry_random_walk;  // Group "odometry_random_walk".
  // How consecutive sessions (the odometry's segment_starts_s: each segment is a session, the
  // motion between them was not measured, e.g. two smartphone traces) are linked:
  //   "none": no edge is invented; each session has its own free SE2 offset, fixed by radio
  //           closures (and session placement, session_placement.h); the gauge is fixed once
  //           per connected component of the session graph (see BuildPoseGraph).
  //   "gap":  an "odometry-gap" edge keeps the odometry's relative pose across the start as a
  //           weak prior with the standard deviations below (the behaviour before sessions).
  std::string session_link = "none";
  // "gap" edges: translation std (m) ...
  double segment_gap_sigma_xy_m = 30.0;
  // ... and rotation (rad).
  double segment_gap_sigma_theta_rad = 0.5;

  void Visit(FieldVisitor& v);
  void Check() const;
};

// One constraints file: its path (for error messages) and its constraints.
struct ConstraintFile {
  std::string path;
  std::vector<Constraint> constraints;
};

struct BuildInfo {
  int num_nodes = 0;
  int num_constraint_nodes = 0;   // Distinct constraint endpoint times.
  int num_anchored_ends = 0;      // Distance constraint ends on a lever arm (distance_ends).
  int num_odometry_edges = 0;     // Including the segment-gap edges ...
  int num_segment_gap_edges = 0;  // ... of family "odometry-gap".
  int num_se2_edges = 0;
  int num_distance_edges = 0;
  int num_skipped_same_node = 0;  // Constraints whose two ends fall on the same node.
  int num_sessions = 1;           // 1 + the odometry's segment starts.
};

// Session index of a time: SessionOf (pipeline/core/trajectory.h).

// Per node, its session's connected component in the graph of sessions joined by edges
// (odometry edges join only within a session, "gap" edges join consecutive ones): components
// numbered 0.. in order of their first node.
std::vector<int> SessionComponents(const PoseGraph& graph, int num_sessions);

// One fixed node per connected component of the session graph: its first node.
std::vector<int> GaugeNodes(const PoseGraph& graph, int num_sessions);

// Builds the graph. Initial estimates: the odometry at node times, or `initial` (when not
// null) interpolated at node times; beyond the ends of `initial` its end pose is carried on
// with the odometry's relative motion.
//
// odometry_edges "gaps": let S be the nodes that are SE2-constraint endpoints. Between two
// consecutive S nodes s < s' that an SE2 constraint links directly, the nodes in between are
// attached to s by an odometry chain that does not reach s' (no path parallel to the
// constraint); every other consecutive pair gets an odometry edge (bridging the gaps of e.g.
// an ICP chain).
//
// Throws InputError(file, 0, "constraints[k]...") when a constraint time is outside the odometry
// time span or between two sessions (BetweenSessions), or an information matrix is not symmetric
// positive semi-definite, and InputError(odometry_path, ...) for an odometry with fewer than 2
// poses.
//
// `segment_starts_s`: the odometry's segment starts (from ReadTrajectoryJson), i.e. session
// boundaries; graph.session holds each node's session. An odometry edge whose interval contains
// one is left out (session_link "none") or an "odometry-gap" edge ("gap"). The graph's fixed
// nodes are GaugeNodes: node 0 for a single session.
PoseGraph BuildPoseGraph(const Trajectory& odometry, const std::string& odometry_path,
                         const std::vector<ConstraintFile>& files, const Trajectory* initial,
                         const GraphOptions& options, BuildInfo* info = nullptr,
                         const std::vector<double>& segment_starts_s = {});

}  // namespace rs
