// A 2D pose graph and its Ceres solver. Nodes are SE(2) poses (identified by time in the
// pipeline, by index here); edges are relative-pose (SE2) or distance measurements.
// Ceres headers stay in pose_graph.cc.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/core/se2.h"
#include "pipeline/core/types.h"

namespace rs {

struct GraphEdge {
  enum class Type { kSe2, kDistance };
  Type type = Type::kSe2;
  int i = 0, j = 0;
  // kSe2: measured i_from_j and its 3x3 information over (x, y, theta).
  Se2 i_from_j;
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  // kDistance: measured ||p_i - p_j|| (m) and its standard deviation (m); with form kWithin,
  // the bound (m) and the scale of the cost beyond it (m).
  double distance_m = 0.0;
  double sigma_m = 1.0;
  DistanceForm form = DistanceForm::kGaussian;
  // kDistance: the measured points in the frames of nodes i and j (m), p = t + R(theta) end:
  // a constraint end anchored to a nearby node by the odometry between them
  // (GraphOptions::distance_ends "anchored"); zero when the end is the node itself.
  Eigen::Vector2d end_i_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d end_j_m = Eigen::Vector2d::Zero();
  // Constraint family (the constraint's source: "odometry", "wifi", "icp", ...); selects the
  // robust loss and groups residual statistics.
  std::string family;
  // Multiplies the edge's (robust) cost; 0 leaves the edge out of the solve (kept in the
  // statistics). Set by the GNC outer loop (robust.h).
  double weight = 1.0;
  // Index of the constraint this edge came from, over all constraint files in order
  // (BuildPoseGraph); -1 for odometry edges.
  int constraint_index = -1;
};

struct PoseGraph {
  std::vector<double> times_s;       // One per node (g2o graphs: the vertex id).
  std::vector<Se2> world_from_node;  // Estimates; initial values before Solve.
  std::vector<GraphEdge> edges;
  std::vector<int> fixed_nodes = {0};  // Held constant (gauge freedom).
  // Per node, the index of its session (a separately recorded piece of the campaign with its
  // own odometry frame; BuildPoseGraph); empty = one session.
  std::vector<int> session;
};

// Robust loss for one family. type: "none", "huber", "cauchy", or "gnc" (truncated least
// squares by graduated non-convexity, solved by SolveRobust in robust.h; SolvePoseGraph alone
// treats it as "none" with the edge weights); scale in whitened units (standard deviations)
// at which the loss turns from quadratic to robust (gnc: the truncation threshold).
struct LossSpec {
  std::string family;  // "*" matches any family without its own entry.
  std::string type = "none";
  double scale = 1.0;
};

// Parses "family:type[:scale]" (e.g. "wifi:cauchy:2", "odometry:none"); false if malformed.
bool ParseLossSpec(const std::string& text, LossSpec* spec);

// The loss spec of a family: its own entry, else "*", else null (first match wins).
const LossSpec* FindLoss(const std::vector<LossSpec>& losses, const std::string& family);

struct SolverOptions {
  int max_iterations = 100;
  double function_tolerance = 1e-6;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  int num_threads = 1;
  // Distance residual smoothing (m): ||d|| is evaluated as sqrt(|d|^2 + eps^2), see
  // DistanceResidual.
  double distance_epsilon_m = 1e-3;
  std::vector<LossSpec> losses;  // First match wins; no match = no robust loss.
  // Initial estimate (pipeline/graph/initialize.h): "given" (graph.world_from_node),
  // "spanning_tree", "orientation_first", or "auto": the orientation-first guess when its cost
  // (robust losses included) is lower than the given estimate's, else the given estimate;
  // always the given estimate for a graph with distance edges, which that guess ignores.
  std::string initialization = "auto";
  // First minimizer: "levenberg_marquardt" or "dogleg" (Powell's dog-leg).
  std::string trust_region = "levenberg_marquardt";
  // When the first minimizer stops at max_iterations, the other trust-region strategy
  // continues from its result for up to this many iterations (0 = no fallback). Off by
  // default: on the ILC 2.0 floor (real PDR + WiFi), where LM stops at the cap, dog-leg went
  // on to a lower cost but a worse trajectory when tried by hand. The cap is reported as a
  // warning either way.
  int fallback_iterations = 0;
  // Sparse Cholesky back-end of the normal equations: "suite_sparse" (CHOLMOD) or
  // "eigen_sparse" (Eigen's simplicial LDL^T).
  std::string sparse_backend = "suite_sparse";
  // Linear solver of each trust-region step. "sparse_cholesky": sparse Cholesky of the normal
  // equations (exact steps; the factor fills in with the closures of revisited space).
  // "cgnr_chain": conjugate gradients on the normal equations, preconditioned by the exact
  // factor of the odometry chain alone (the SE2 edges between consecutive nodes), a subgraph
  // preconditioner after Dellaert, Carlson, Ila, Ni and Thorpe, "Subgraph-preconditioned
  // conjugate gradients for large scale SLAM" (IROS 2010): the chain's factor has no fill-in,
  // so an iteration costs O(nodes + edges) times the CG steps; the steps are inexact (Ceres'
  // inexact-Newton forcing sequence). Off by default: it ends slightly above the Cholesky chi2
  // on the shared g2o graphs at a higher CPU cost (make bench, cgnr_chain rows), and it is
  // faster only on large revisited graphs.
  std::string linear_solver = "sparse_cholesky";
};

// Throws std::invalid_argument naming the field if an option is out of range.
void CheckSolverOptions(const SolverOptions& options);

// Residual statistics of one family, on whitened residuals (each residual block's
// sqrt-information-weighted vector r; cost = 0.5 |r|^2 summed).
struct FamilyStats {
  std::string family;
  int num_edges = 0;
  double initial_cost = 0.0;  // 0.5 sum |r|^2 without robust loss, at the initial values.
  double final_cost = 0.0;    // Same at the solution.
  double rms_whitened = 0.0;  // sqrt(sum |r|^2 / num_edges) at the solution.
  double max_whitened = 0.0;  // max |r| at the solution.
  // kDistance only: RMS of (||p_i - p_j|| - z) (kWithin edges: of max(0, ||p_i - p_j|| - z)).
  double rms_distance_error_m = 0.0;
};

struct SolveSummary {
  double initial_cost = 0.0;  // Ceres cost (with robust losses).
  double final_cost = 0.0;
  int iterations = 0;  // Ceres iterations (successful + unsuccessful).
  int successful_iterations = 0;
  std::string termination;     // "CONVERGENCE", "NO_CONVERGENCE", "FAILURE", ... (last run)
  std::string initialization;  // The initial estimate used: given | spanning_tree | ...
  std::string strategy;        // Minimizers run, e.g. "levenberg_marquardt+dogleg".
  // Not fatal, but the result may not be a minimum (e.g. "NO_CONVERGENCE after 200
  // iterations"). Stages print them and write them into their outputs.
  std::vector<std::string> warnings;
  bool usable = false;
  double solve_time_s = 0.0;  // Wall clock; for reports only, never written to outputs.
  int num_nodes = 0, num_edges = 0;
  std::vector<FamilyStats> families;  // Sorted by family name.
};

// Optimizes graph.world_from_node in place: the initial estimate of options.initialization,
// then the trust-region minimizer (sparse normal Cholesky), with the fallback minimizer when the
// first stops at its iteration cap.
// Throws std::invalid_argument for edges with out-of-range node indices.
SolveSummary SolvePoseGraph(PoseGraph& graph, const SolverOptions& options);

// Distance residual r = (sqrt(|p_i - p_j|^2 + eps^2) - z) / sigma: the paper's radio loop
// closure, a distance z (from the fingerprint similarity model) between two positions. Smooth
// everywhere: at p_i == p_j the Jacobian is exactly zero instead of NaN. Evaluated through the same
// Ceres cost function the solver uses; jacobian_i / jacobian_j (may be null) are d r / d(x, y,
// theta) of pose i and j.
double DistanceResidual(const Se2& world_from_i, const Se2& world_from_j, double distance_m,
                        double sigma_m, double epsilon_m, Eigen::Vector3d* jacobian_i = nullptr,
                        Eigen::Vector3d* jacobian_j = nullptr);

// The residual of a kDistance edge in its form: DistanceResidual for kGaussian; for kWithin
// (a one-sided "within z" cost) r = max(0, sqrt(|p_i - p_j|^2 + eps^2) - z) / sigma, zero with a
// zero Jacobian while the poses are at most z apart, growing linearly (the cost
// quadratically) beyond. p_i and p_j are the edge's end points (DistanceEnds), not the node
// positions, when the edge has lever arms (end_i_m, end_j_m).
double DistanceEdgeResidual(const Se2& world_from_i, const Se2& world_from_j, const GraphEdge& e,
                            double epsilon_m, Eigen::Vector3d* jacobian_i = nullptr,
                            Eigen::Vector3d* jacobian_j = nullptr);

// The measured points of a kDistance edge in the world: t_i + R_i end_i_m and t_j + R_j end_j_m.
std::pair<Eigen::Vector2d, Eigen::Vector2d> DistanceEnds(const Se2& world_from_i,
                                                         const Se2& world_from_j,
                                                         const GraphEdge& e);

// SE2 residual (g2o convention): r = L^T e with e = (R_ij^T (R_i^T (t_j - t_i) - t_ij),
// wrap(theta_j - theta_i - theta_ij)) and information = L L^T.
Eigen::Vector3d Se2Residual(const Se2& world_from_i, const Se2& world_from_j, const Se2& i_from_j,
                            const Eigen::Matrix3d& information);

// Sum of 0.5 |r|^2 over all edges without robust losses.
double GraphCost(const PoseGraph& graph, double distance_epsilon_m = 1e-3);

}  // namespace rs
