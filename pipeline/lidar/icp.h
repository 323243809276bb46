// Fast 2D scan matcher: point-to-line ICP ("point-to-plane" in 2D) over a KD-tree, with a
// Huber kernel, a correspondence distance that shrinks once the fit settles, fitness and
// inlier counts as PCL reports them, a covariance from the fit, and the paper's acceptance
// rule (AcceptMatch) that every LiDAR stage judges a match by.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/se2.h"
#include "pipeline/lidar/kdtree2d.h"

namespace rs {

struct IcpOptions {
  // Iteration cap.
  int max_iterations = 40;
  // Correspondence distance while the fit is coarse (m).
  double coarse_correspondence_m = 1.0;
  // Correspondence distance once the coarse fit has settled; also the distance within which
  // source points count as matched (IcpResult::num_matched) (m).
  double max_correspondence_m = 0.3;
  // Source points whose nearest target point lies within this distance enter the fitness
  // (IcpResult::fitness_m2) in full (m); 0 = every source point (PCL's getFitnessScore()
  // default). It is the coarse correspondence distance by default, so a fitness can reach
  // 1 m^2 and the paper's fitness < 0.1 rejects a match whose points sit between the matched
  // distance and it; wholly unseen areas (through doors, behind clutter) stay out: uncapped
  // over every point, a correct revisit of a cluttered room 0.6 m away scores 0.12 m^2.
  double fitness_range_m = 1.0;
  // Huber kernel width on point-to-line residuals (m).
  double huber_m = 0.05;
  // Neighbours used for a target point's line normal.
  int normal_neighbours = 6;
  // Target points are in scan order (PrepareScan keeps it): take a point's normal from its
  // scan-order neighbours (normal_neighbours / 2 on each side) within normal_radius_m, and
  // search the k nearest only when fewer than 3 qualify. false: always the k-NN search.
  bool scan_order_normals = true;
  // Neighbours beyond this distance are not used for normals (m).
  double normal_radius_m = 0.5;
  // A target point is used only if its neighbourhood is line-like: smallest / largest
  // eigenvalue of the neighbour covariance below this.
  double max_line_eigen_ratio = 0.3;
  // Stop when an update moves less than this (m) ...
  double convergence_translation_m = 1e-4;
  // ... and turns less than this (rad).
  double convergence_rotation_rad = 1e-4;
  // Floor on the residual standard deviation used for the covariance (m).
  double min_residual_sigma_m = 0.01;
  // The fit's covariance is multiplied by this (ICP covariances are optimistic).
  double covariance_scale = 4.0;
  // Floors added to the covariance: translation (m) and rotation (rad) standard deviations.
  double min_sigma_xy_m = 0.02;
  double min_sigma_theta_rad = 0.005;

  void Visit(FieldVisitor& v);
  void Check() const;
};

struct IcpResult {
  Se2 target_from_source;
  // Mean squared distance from the source points to their nearest target points at the final
  // pose, over every source point whose nearest target point lies within fitness_range_m
  // (pcl::Registration::getFitnessScore(fitness_range_m)), not only the matched ones: the
  // score the paper's rule "fitness < 0.1" is applied to (m^2). A perfect match of scans with
  // 1 cm noise and 0.1 m voxels scores about 1e-3; a misaligned one up to fitness_range_m^2.
  double fitness_m2 = 0.0;
  int num_matched = 0;  // Source points within max_correspondence_m after the fit.
  int num_source = 0;
  int iterations = 0;
  bool converged = false;
  double rms_line_residual_m = 0.0;  // Of the point-to-line residuals used in the last step.
  // Over (x, y, theta) in the g2o error convention of a relative-pose edge (translation error
  // rotated into the measured frame): inverse of sigma^2 (J^T J)^-1 * scale + floors.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
};

// A target scan prepared for repeated matching: KD-tree and line normals. Points should be
// in scan order (see IcpOptions::scan_order_normals).
class IcpTarget {
 public:
  IcpTarget(std::vector<Eigen::Vector2d> points, const IcpOptions& options);

  // Aligns source points (in their own frame) starting at `guess` = target_from_source.
  IcpResult Align(const std::vector<Eigen::Vector2d>& source, const Se2& guess) const;

  // Fitness (m^2, see IcpResult::fitness_m2) of the source at a pose, and the
  // count of source points whose nearest target point lies within match_distance_m.
  double Fitness(const std::vector<Eigen::Vector2d>& source, const Se2& target_from_source,
                 double match_distance_m, int* num_matched) const;

  size_t size() const { return tree_.size(); }

 private:
  IcpOptions options_;
  KdTree2d tree_;
  std::vector<Eigen::Vector2d> normals_;  // Unit normal per target point (zero = unusable).
};

// One-shot convenience: builds the target and aligns.
IcpResult MatchScans(const std::vector<Eigen::Vector2d>& target,
                     const std::vector<Eigen::Vector2d>& source, const Se2& guess,
                     const IcpOptions& options);

// The paper's acceptance rule for a scan match (Liu et al., Sec. Radio+LiDAR SLAM): fitness
// (IcpResult::fitness_m2) below max_fitness_m2 and more matched source points than
// min_matched_ratio times the two scans' average point count, both strict. The one rule
// rs-lidar-odometry and rs-lidar-loops accept matches by (paper: 0.1 m^2 and 0.5).
bool AcceptMatch(const IcpResult& match, size_t num_points_target, size_t num_points_source,
                 double max_fitness_m2, double min_matched_ratio);

}  // namespace rs
