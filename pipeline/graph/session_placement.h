// Session placement (issue 10): estimates world_from_session of every session of a
// multi-session campaign from its cross-session radio closures, before the joint pose graph
// optimisation (RunOptimize uses it as the initial guess and to fix the gauge).
//
// A radio closure says "these two fingerprints were taken about mean_m apart". Placement
// treats it as a point match p_world(i) ~ world_from_session * p_session(j) whose error is the
// unknown true distance, of scale s = sqrt(mean_m^2 + sigma_m^2) (its RMS under the model);
// whitened residual r = |p_world(i) - T p_session(j)| / s.
//
// Sessions are placed by agglomerative merging over the session graph (Kruskal's maximum
// spanning tree order, weighted by closure counts): every session starts as its own component
// in its odometry frame; the pair of components with the most closures between them is
// registered, all those closures at once, and the smaller component (fewer nodes) is moved
// onto the larger one:
//   1. RANSAC (Fischler and Bolles 1981) over minimal samples: one closure for model
//      "translation" (headings already share a frame, e.g. ILC's compass headings; then
//      T = p_world - p_session), two closures for "se2" (rotation from the two baselines);
//      MSAC score sum min(r^2, c^2) (Torr and Zisserman 2000), c = inlier_sigma;
//   2. refinement by truncated least squares (the TLS cost of Yang et al. 2020, robust.h):
//      weighted rigid fits (Umeyama 1991, core's AlignSe2Weighted) on the closures within c,
//      repeated until the inlier set is stable (the local optimisation of LO-RANSAC, Chum et
//      al. 2003).
// The merge is accepted when at least min_inliers closures, and min_inlier_share of them,
// are inliers; a failed pair is tried again once either component has grown. It stops when no
// pair with min_inliers closures is left. The components are then relabelled by size:
// component 0 (most nodes) is the placed one; sessions of the others have no radio tie to it
// and are reported unplaced (a lone session keeps its odometry guess).
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/se2.h"
#include "pipeline/graph/pose_graph.h"

namespace rs {

struct SessionPlacementOptions {
  // Run placement before the joint solve of a multi-session graph with session_link "none"
  // (false: every session starts at its odometry guess; the gauge still once per component).
  bool enabled = true;
  // "se2": each session's heading is unknown (robots, wheel odometry); "translation": all
  // sessions' headings share one frame (compass-referenced PDR), only positions are unknown.
  std::string model = "se2";
  // c: inlier threshold on the whitened residual (sigmas). The distance given similarity has
  // a long tail beyond mean + sigma; at 2 a registration between correctly matched sessions
  // could fail (chosen on the split building world, judged on the split held-out world:
  // docs/results.md, multi-session campaigns).
  double inlier_sigma = 3.0;
  int min_inliers = 4;            // inlier closures needed to merge two components
  double min_inlier_share = 0.3;  // share of the closures between them that must be inliers
  // se2 samples whose two closures lie closer than this times the larger noise scale s
  // (in either session) are skipped: their rotation is undetermined.
  double min_baseline_sigma = 2.0;
  int max_hypotheses = 500;  // RANSAC samples per registration (every one when fewer)
  int seed = 1;  // RANSAC sampling seed (se2 only; translation tries closures by similarity)
  int max_refinements = 20;  // TLS refinement rounds per registration

  void Visit(FieldVisitor& v);
  void Check() const;
};

// A graph node for placement: its session and its pose in that session's frame.
struct PlacementNode {
  int session = 0;
  Se2 session_from_node;
};

// A radio closure between two nodes (indices into the nodes); only those between different
// sessions are used.
struct PlacementClosure {
  int i = 0, j = 0;
  double mean_m = 0.0;      // the model's mean distance at the closure's similarity (m)
  double sigma_m = 1.0;     // the model's standard deviation there (m)
  double similarity = 0.0;  // orders the translation hypotheses (most similar first)
  // The measured points in the frames of nodes i and j (the distance edge's lever arms,
  // pose_graph.h; zero when the closure's ends are the nodes themselves).
  Eigen::Vector2d end_i_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d end_j_m = Eigen::Vector2d::Zero();
};

// An SE2 constraint between nodes of two sessions (e.g. a LiDAR loop closure between sessions
// in optimize_lidar): node j's pose in node i's frame with its information. One tie fixes the
// two sessions' relative pose by itself; the joint solve links them whatever placement does,
// so ties always merge (before any radio closure; the hypothesis of the tie that agrees
// best with the others, MSAC over their whitened SE2 errors sqrt(e' information e)).
struct PlacementTie {
  int i = 0, j = 0;
  Se2 i_from_j;
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
};

struct SessionPlacement {
  std::vector<Se2> world_from_session;  // One per session.
  std::vector<int> component;           // Per session; 0 = the placed (largest) component.
  std::vector<bool> placed;             // component == 0.
  // Per session that was the root of a moved component: the session of the other component
  // with most inlier closures in that merge; -1 otherwise.
  std::vector<int> parent;
  std::vector<int> num_closures;  // Per session: closures to other sessions of its component ...
  std::vector<int> num_inliers;   // ... and how many were inliers of a merge.
  std::vector<bool> inlier;       // Per closure: an inlier of the merge that joined its ends.
  std::vector<int> num_ties;      // Per session: ties to other sessions of its component.
  int num_components = 0;
  int num_registrations = 0;  // Registrations tried (accepted or not).
};

// Places `num_sessions` sessions (node sessions must be in [0, num_sessions)): first the
// components joined by `ties` (in the agglomerative order above, by tie counts), then by the
// radio closures. Throws std::invalid_argument for node, closure or tie indices out of range.
SessionPlacement PlaceSessions(int num_sessions, const std::vector<PlacementNode>& nodes,
                               const std::vector<PlacementClosure>& closures,
                               const SessionPlacementOptions& options,
                               const std::vector<PlacementTie>& ties = {});

// Placement of a built pose graph's sessions (graph.session; RunOptimize, before the joint
// solve): closures are its distance edges between sessions, with the model's mean / sigma
// (edge.distance_m / sigma_m) and edge_similarity[k] of edge k (0 when shorter); ties its SE2
// edges between sessions (but "odometry-gap" ones). Moves every
// node of session s by world_from_session[s], removes the distance edges between sessions of
// different components (nothing ties those components: such an edge would only pull two
// separately fixed frames), and fixes one node per remaining component (GaugeNodes).
// `num_dropped` (may be null) receives the number of removed edges.
SessionPlacement PlaceGraphSessions(PoseGraph& graph, int num_sessions,
                                    const std::vector<double>& edge_similarity,
                                    const SessionPlacementOptions& options,
                                    int* num_dropped = nullptr);

}  // namespace rs
