#include "pipeline/lidar/icp.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace rs {

void IcpOptions::Visit(FieldVisitor& v) {
  v.Field("max_iterations", &max_iterations, "iteration cap");
  v.Field("coarse_correspondence_m", &coarse_correspondence_m,
          "correspondence distance while the fit is coarse (m)");
  v.Field("max_correspondence_m", &max_correspondence_m,
          "correspondence distance of the fine fit, the fitness score and the matched count (m)");
  v.Field("huber_m", &huber_m, "Huber kernel width on point-to-line residuals (m)");
  v.Field("normal_neighbours", &normal_neighbours, "neighbours for a target point's normal");
  v.Field("scan_order_normals", &scan_order_normals,
          "normals from scan-order neighbours (k-NN when too few); false = always k-NN");
  v.Field("normal_radius_m", &normal_radius_m, "neighbours farther are ignored for normals (m)");
  v.Field("max_line_eigen_ratio", &max_line_eigen_ratio,
          "use a target point only if its neighbourhood is line-like (eigenvalue ratio below)");
  v.Field("convergence_translation_m", &convergence_translation_m,
          "stop when an update moves less (m) ...");
  v.Field("convergence_rotation_rad", &convergence_rotation_rad, "... and turns less (rad)");
  v.Field("min_residual_sigma_m", &min_residual_sigma_m,
          "floor on the residual standard deviation for the covariance (m)");
  v.Field("covariance_scale", &covariance_scale, "factor on the fit's covariance");
  v.Field("min_sigma_xy_m", &min_sigma_xy_m, "translation std floor added to the covariance (m)");
  v.Field("min_sigma_theta_rad", &min_sigma_theta_rad,
          "rotation std floor added to the covariance (rad)");
}

void IcpOptions::Check() const {
  Require(max_iterations >= 1, "max_iterations", "must be >= 1");
  Require(max_correspondence_m > 0.0, "max_correspondence_m", "must be > 0");
  Require(coarse_correspondence_m >= max_correspondence_m, "coarse_correspondence_m",
          "must be >= max_correspondence_m");
  Require(huber_m > 0.0, "huber_m", "must be > 0");
  Require(normal_neighbours >= 3, "normal_neighbours", "must be >= 3");
  Require(normal_radius_m > 0.0, "normal_radius_m", "must be > 0");
  Require(max_line_eigen_ratio > 0.0 && max_line_eigen_ratio <= 1.0, "max_line_eigen_ratio",
          "must be in (0, 1]");
  Require(convergence_translation_m > 0.0, "convergence_translation_m", "must be > 0");
  Require(convergence_rotation_rad > 0.0, "convergence_rotation_rad", "must be > 0");
  Require(min_residual_sigma_m > 0.0, "min_residual_sigma_m", "must be > 0");
  Require(covariance_scale > 0.0, "covariance_scale", "must be > 0");
  Require(min_sigma_xy_m > 0.0, "min_sigma_xy_m", "must be > 0");
  Require(min_sigma_theta_rad > 0.0, "min_sigma_theta_rad", "must be > 0");
}

IcpTarget::IcpTarget(std::vector<Eigen::Vector2d> points, const IcpOptions& options)
    : options_(options), tree_(std::move(points)) {
  const int n = static_cast<int>(tree_.size());
  normals_.assign(n, Eigen::Vector2d::Zero());
  std::vector<int> nn;
  const double radius_sq = options_.normal_radius_m * options_.normal_radius_m;
  const int half_window = options_.normal_neighbours / 2;
  for (int i = 0; i < n; ++i) {
    // Points come in scan order: the neighbours along the scan within the radius are the
    // line's points. Too few (scan order broken, gaps) -> k-NN search.
    nn.clear();
    if (options_.scan_order_normals) {
      for (int k = std::max(0, i - half_window); k <= std::min(n - 1, i + half_window); ++k) {
        if ((tree_.point(k) - tree_.point(i)).squaredNorm() <= radius_sq) nn.push_back(k);
      }
    }
    if (static_cast<int>(nn.size()) < std::min(3, half_window + 1)) {
      tree_.KNearest(tree_.point(i), options_.normal_neighbours, radius_sq, &nn);
    }
    if (nn.size() < 3) continue;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int k : nn) mean += tree_.point(k);
    mean /= static_cast<double>(nn.size());
    double cxx = 0.0, cxy = 0.0, cyy = 0.0;
    for (int k : nn) {
      const Eigen::Vector2d d = tree_.point(k) - mean;
      cxx += d.x() * d.x();
      cxy += d.x() * d.y();
      cyy += d.y() * d.y();
    }
    // Closed-form eigen decomposition of the 2x2 neighbour covariance.
    const double half_trace = 0.5 * (cxx + cyy);
    const double root = std::hypot(0.5 * (cxx - cyy), cxy);
    const double lo = half_trace - root, hi = half_trace + root;
    if (!(hi > 0.0) || lo > options_.max_line_eigen_ratio * hi) continue;
    // Eigenvector of the smallest eigenvalue: (cxy, lo - cxx) or (lo - cyy, cxy).
    const Eigen::Vector2d a(cxy, lo - cxx), b(lo - cyy, cxy);
    const Eigen::Vector2d& n = a.squaredNorm() >= b.squaredNorm() ? a : b;
    const double norm = n.norm();
    normals_[i] = norm > 0.0 ? Eigen::Vector2d(n / norm) : Eigen::Vector2d(0.0, 1.0);
  }
}

double IcpTarget::Fitness(const std::vector<Eigen::Vector2d>& source, const Se2& target_from_source,
                          double max_distance_m, int* num_matched) const {
  const double max_sq = max_distance_m * max_distance_m;
  double sum = 0.0;
  int matched = 0;
  for (const Eigen::Vector2d& p : source) {
    double d_sq = 0.0;
    if (tree_.Nearest(target_from_source * p, max_sq, &d_sq) >= 0) {
      sum += d_sq;
      ++matched;
    }
  }
  if (num_matched != nullptr) *num_matched = matched;
  return matched > 0 ? sum / matched : std::numeric_limits<double>::infinity();
}

IcpResult IcpTarget::Align(const std::vector<Eigen::Vector2d>& source, const Se2& guess) const {
  IcpResult result;
  result.num_source = static_cast<int>(source.size());
  double x = guess.x(), y = guess.y(), theta = guess.theta();
  bool fine = options_.coarse_correspondence_m <= options_.max_correspondence_m;
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
  double weighted_sq = 0.0, weight_sum = 0.0;
  int used = 0;
  double nn_sq_sum = 0.0;  // Point-to-point terms of the last iteration, for the fitness.
  int nn_count = 0;
  for (int iter = 0; iter < options_.max_iterations; ++iter) {
    const double dist_m = fine ? options_.max_correspondence_m : options_.coarse_correspondence_m;
    const double max_sq = dist_m * dist_m;
    const double c = std::cos(theta), s = std::sin(theta);
    hessian.setZero();
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    weighted_sq = weight_sum = nn_sq_sum = 0.0;
    used = nn_count = 0;
    for (const Eigen::Vector2d& p : source) {
      const Eigen::Vector2d q(c * p.x() - s * p.y() + x, s * p.x() + c * p.y() + y);
      double d_sq = 0.0;
      const int k = tree_.Nearest(q, max_sq, &d_sq);
      if (k < 0) continue;
      nn_sq_sum += d_sq;
      ++nn_count;
      const Eigen::Vector2d& n = normals_[k];
      if (n.x() == 0.0 && n.y() == 0.0) continue;
      // Point-to-line residual r = n . (T p - q_k), Jacobian over (x, y, theta).
      const double r = n.dot(q - tree_.point(k));
      const Eigen::Vector2d dq_dtheta(-s * p.x() - c * p.y(), c * p.x() - s * p.y());
      const Eigen::Vector3d j(n.x(), n.y(), n.dot(dq_dtheta));
      const double abs_r = std::abs(r);
      const double w = abs_r <= options_.huber_m ? 1.0 : options_.huber_m / abs_r;
      hessian += w * j * j.transpose();
      gradient += w * r * j;
      weighted_sq += w * r * r;
      weight_sum += w;
      ++used;
    }
    result.iterations = iter + 1;
    if (used < 3) break;
    const Eigen::Matrix3d damped =
        hessian + (1e-9 * hessian.trace() + 1e-12) * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d step = -damped.ldlt().solve(gradient);
    if (!step.allFinite()) break;
    x += step(0);
    y += step(1);
    theta = NormalizeAngle(theta + step(2));
    const bool small = step.head<2>().norm() < options_.convergence_translation_m &&
                       std::abs(step(2)) < options_.convergence_rotation_rad;
    // Coarse stage ends once updates fall below 100x the convergence thresholds.
    const bool settled = step.head<2>().norm() < 100 * options_.convergence_translation_m &&
                         std::abs(step(2)) < 100 * options_.convergence_rotation_rad;
    if (!fine && settled) {
      fine = true;
    } else if (fine && small) {
      result.converged = true;
      break;
    }
  }
  result.target_from_source = Se2(x, y, theta);
  if (result.converged) {
    // The last step moved less than the convergence thresholds: its correspondences (at
    // max_correspondence_m) give the fitness at the final pose.
    result.num_matched = nn_count;
    result.fitness_m2 =
        nn_count > 0 ? nn_sq_sum / nn_count : std::numeric_limits<double>::infinity();
  } else {
    result.fitness_m2 = Fitness(source, result.target_from_source, options_.max_correspondence_m,
                                &result.num_matched);
  }
  result.rms_line_residual_m = weight_sum > 0 ? std::sqrt(weighted_sq / weight_sum) : 0.0;

  // Covariance of the fit: sigma^2 (J^T W J)^-1, sigma^2 from the weighted residuals.
  const double dof = std::max(1.0, weight_sum - 3.0);
  const double sigma = std::max(options_.min_residual_sigma_m, std::sqrt(weighted_sq / dof));
  Eigen::Matrix3d fit_information = hessian / (sigma * sigma);
  if (used < 3) fit_information.setZero();
  // Regularize degenerate directions (corridors) before inverting: at most 1e6 m^2 variance.
  const Eigen::Matrix3d fit_covariance =
      (fit_information + 1e-6 * Eigen::Matrix3d::Identity()).inverse() * options_.covariance_scale;
  Eigen::Matrix3d covariance = fit_covariance;
  covariance(0, 0) += options_.min_sigma_xy_m * options_.min_sigma_xy_m;
  covariance(1, 1) += options_.min_sigma_xy_m * options_.min_sigma_xy_m;
  covariance(2, 2) += options_.min_sigma_theta_rad * options_.min_sigma_theta_rad;
  // Parameters perturb the translation in the target frame; the g2o edge error is the
  // translation error rotated into the measured frame: e = A delta, A = diag(R^T, 1).
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  a.topLeftCorner<2, 2>() = result.target_from_source.rotation().transpose();
  covariance = a * covariance * a.transpose();
  covariance = 0.5 * (covariance + covariance.transpose());
  result.covariance = covariance;
  result.information = covariance.inverse();
  result.information = 0.5 * (result.information + result.information.transpose());
  return result;
}

IcpResult MatchScans(const std::vector<Eigen::Vector2d>& target,
                     const std::vector<Eigen::Vector2d>& source, const Se2& guess,
                     const IcpOptions& options) {
  return IcpTarget(target, options).Align(source, guess);
}

}  // namespace rs
