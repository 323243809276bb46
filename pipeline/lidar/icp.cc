#include "pipeline/lidar/icp.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace rs {

void IcpOptions::Visit(FieldVisitor& v) {
  v.Field("max_iterations", &max_iterations, "iteration cap");
  v.Field("coarse_correspondence_m", &coarse_correspondence_m,
          "correspondence distance while the fit is coarse (m)");
  v.Field("max_correspondence_m", &max_correspondence_m,
          "correspondence distance of the fine fit and of the matched count (m)");
  v.Field("fitness_range_m", &fitness_range_m,
          "source points within this of the target enter the fitness (m); 0 = all (PCL default)");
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
  Require(fitness_range_m == 0.0 || fitness_range_m >= max_correspondence_m, "fitness_range_m",
          "must be 0 or >= max_correspondence_m");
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

namespace {

// Unit normal of the line through the points `nn` of the tree: the eigenvector of the smallest
// eigenvalue of their covariance (closed form in 2D); zero when fewer than 3 points or the
// neighbourhood is not line-like (smallest / largest eigenvalue above max_eigen_ratio).
Eigen::Vector2d LineNormal(const KdTree2d& tree, const std::vector<int>& nn,
                           double max_eigen_ratio) {
  if (nn.size() < 3) return Eigen::Vector2d::Zero();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int k : nn) mean += tree.point(k);
  mean /= static_cast<double>(nn.size());
  double cxx = 0.0, cxy = 0.0, cyy = 0.0;
  for (int k : nn) {
    const Eigen::Vector2d d = tree.point(k) - mean;
    cxx += d.x() * d.x();
    cxy += d.x() * d.y();
    cyy += d.y() * d.y();
  }
  const double half_trace = 0.5 * (cxx + cyy);
  const double root = std::hypot(0.5 * (cxx - cyy), cxy);
  const double lo = half_trace - root, hi = half_trace + root;
  if (!(hi > 0.0) || lo > max_eigen_ratio * hi) return Eigen::Vector2d::Zero();
  // Eigenvector of the smallest eigenvalue: (cxy, lo - cxx) or (lo - cyy, cxy).
  const Eigen::Vector2d a(cxy, lo - cxx), b(lo - cyy, cxy);
  const Eigen::Vector2d& n = a.squaredNorm() >= b.squaredNorm() ? a : b;
  const double norm = n.norm();
  return norm > 0.0 ? Eigen::Vector2d(n / norm) : Eigen::Vector2d(0.0, 1.0);
}

}  // namespace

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
    normals_[i] = LineNormal(tree_, nn, options_.max_line_eigen_ratio);
  }
}

double IcpTarget::Fitness(const std::vector<Eigen::Vector2d>& source, const Se2& target_from_source,
                          double match_distance_m, int* num_matched) const {
  const double match_sq = match_distance_m * match_distance_m;
  const double inf = std::numeric_limits<double>::infinity();
  const double range_sq =
      options_.fitness_range_m > 0.0 ? options_.fitness_range_m * options_.fitness_range_m : inf;
  double sum = 0.0;
  int matched = 0, found = 0;
  for (const Eigen::Vector2d& p : source) {
    double d_sq = 0.0;
    if (tree_.Nearest(target_from_source * p, std::max(range_sq, match_sq), &d_sq) < 0) continue;
    if (d_sq <= match_sq) ++matched;
    if (d_sq > range_sq) continue;
    sum += d_sq;
    ++found;
  }
  if (num_matched != nullptr) *num_matched = matched;
  return found > 0 ? sum / found : inf;
}

bool AcceptMatch(const IcpResult& match, size_t num_points_target, size_t num_points_source,
                 double max_fitness_m2, double min_matched_ratio) {
  const double avg_points = 0.5 * static_cast<double>(num_points_target + num_points_source);
  return match.fitness_m2 < max_fitness_m2 && match.num_matched > min_matched_ratio * avg_points;
}

namespace {

// One correspondence of the point-to-line fit: source point p (own frame), q = T p, and the
// target point k nearest to q.
struct Correspondence {
  Eigen::Vector2d p, q;
  int k = 0;
};

// Nearest-neighbour statistics of one pass, for the fitness (within range_sq) and the matched
// count (within match_sq), uncapped by the correspondence distance.
struct NearestStats {
  double sq_sum = 0.0;
  int count = 0, matched = 0;
};

// Normal equations of the weighted point-to-line residuals (Gauss-Newton, as KISS-ICP's
// BuildLinearSystem), and the weighted squared residuals for the covariance.
struct LinearSystem {
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  double weighted_sq = 0.0, weight_sum = 0.0;
  int used = 0;
};

double SquaredOrInfinite(double distance_m) {
  return distance_m > 0.0 ? distance_m * distance_m : std::numeric_limits<double>::infinity();
}

// Data association: each source point at pose (x, y, theta) with its nearest target point
// within max_sq that has a usable normal; every nearest neighbour within range_sq or match_sq
// also enters *stats.
std::vector<Correspondence> FindCorrespondences(const KdTree2d& tree,
                                                const std::vector<Eigen::Vector2d>& normals,
                                                const std::vector<Eigen::Vector2d>& source,
                                                const Eigen::Vector3d& pose, double max_sq,
                                                double match_sq, double range_sq,
                                                NearestStats* stats) {
  std::vector<Correspondence> out;
  out.reserve(source.size());
  *stats = NearestStats();
  const double c = std::cos(pose(2)), s = std::sin(pose(2));
  for (const Eigen::Vector2d& p : source) {
    const Eigen::Vector2d q(c * p.x() - s * p.y() + pose(0), s * p.x() + c * p.y() + pose(1));
    double d_sq = 0.0;
    const int k = tree.Nearest(q, std::max(range_sq, max_sq), &d_sq);
    if (k < 0) continue;
    if (d_sq <= match_sq) ++stats->matched;
    if (d_sq <= range_sq) {
      stats->sq_sum += d_sq;
      ++stats->count;
    }
    if (d_sq > max_sq) continue;
    const Eigen::Vector2d& n = normals[k];
    if (n.x() == 0.0 && n.y() == 0.0) continue;
    out.push_back({p, q, k});
  }
  return out;
}

// Huber weight of a residual (iteratively reweighted least squares).
double HuberWeight(double residual_m, double huber_m) {
  const double abs_r = std::abs(residual_m);
  return abs_r <= huber_m ? 1.0 : huber_m / abs_r;
}

// Point-to-line residual r = n . (T p - q_k) and its Jacobian over (x, y, theta) (Censi 2008,
// PLICP), Huber-weighted, summed into the normal equations.
LinearSystem BuildLinearSystem(const KdTree2d& tree, const std::vector<Eigen::Vector2d>& normals,
                               const std::vector<Correspondence>& correspondences, double theta,
                               double huber_m) {
  LinearSystem sys;
  const double c = std::cos(theta), s = std::sin(theta);
  for (const Correspondence& m : correspondences) {
    const Eigen::Vector2d& n = normals[m.k];
    const double r = n.dot(m.q - tree.point(m.k));
    const Eigen::Vector2d dq_dtheta(-s * m.p.x() - c * m.p.y(), c * m.p.x() - s * m.p.y());
    const Eigen::Vector3d j(n.x(), n.y(), n.dot(dq_dtheta));
    const double w = HuberWeight(r, huber_m);
    sys.hessian += w * j * j.transpose();
    sys.gradient += w * r * j;
    sys.weighted_sq += w * r * r;
    sys.weight_sum += w;
    ++sys.used;
  }
  return sys;
}

// Gauss-Newton step of the system, slightly damped; non-finite when it is singular.
Eigen::Vector3d SolveStep(const LinearSystem& sys) {
  const Eigen::Matrix3d damped =
      sys.hessian + (1e-9 * sys.hessian.trace() + 1e-12) * Eigen::Matrix3d::Identity();
  return -damped.ldlt().solve(sys.gradient);
}

// Whether a step moves less than factor times the convergence thresholds.
bool StepBelow(const Eigen::Vector3d& step, const IcpOptions& o, double factor) {
  return step.head<2>().norm() < factor * o.convergence_translation_m &&
         std::abs(step(2)) < factor * o.convergence_rotation_rad;
}

// Covariance of the fit over (x, y, theta) in the g2o edge error convention: sigma^2 (J^T W J)^-1
// with sigma^2 from the weighted residuals, scaled, plus the floors (IcpResult::covariance).
Eigen::Matrix3d FitCovariance(const LinearSystem& sys, const Se2& target_from_source,
                              const IcpOptions& o) {
  const double dof = std::max(1.0, sys.weight_sum - 3.0);
  const double sigma = std::max(o.min_residual_sigma_m, std::sqrt(sys.weighted_sq / dof));
  Eigen::Matrix3d fit_information = sys.hessian / (sigma * sigma);
  if (sys.used < 3) fit_information.setZero();
  // Regularize degenerate directions (corridors) before inverting: at most 1e6 m^2 variance.
  Eigen::Matrix3d covariance =
      (fit_information + 1e-6 * Eigen::Matrix3d::Identity()).inverse() * o.covariance_scale;
  covariance(0, 0) += o.min_sigma_xy_m * o.min_sigma_xy_m;
  covariance(1, 1) += o.min_sigma_xy_m * o.min_sigma_xy_m;
  covariance(2, 2) += o.min_sigma_theta_rad * o.min_sigma_theta_rad;
  // Parameters perturb the translation in the target frame; the g2o edge error is the
  // translation error rotated into the measured frame: e = A delta, A = diag(R^T, 1).
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  a.topLeftCorner<2, 2>() = target_from_source.rotation().transpose();
  covariance = a * covariance * a.transpose();
  return 0.5 * (covariance + covariance.transpose());
}

}  // namespace

IcpResult IcpTarget::Align(const std::vector<Eigen::Vector2d>& source, const Se2& guess) const {
  IcpResult result;
  result.num_source = static_cast<int>(source.size());
  Eigen::Vector3d pose(guess.x(), guess.y(), guess.theta());
  // Schedule: the coarse correspondence distance until the updates settle, then the fine one.
  bool fine = options_.coarse_correspondence_m <= options_.max_correspondence_m;
  LinearSystem sys;
  NearestStats stats;  // Of the last pass, for the fitness and the matched count.
  const double match_sq = SquaredOrInfinite(options_.max_correspondence_m);
  const double range_sq = SquaredOrInfinite(options_.fitness_range_m);
  for (int iter = 0; iter < options_.max_iterations; ++iter) {
    const double max_sq =
        SquaredOrInfinite(fine ? options_.max_correspondence_m : options_.coarse_correspondence_m);
    const std::vector<Correspondence> matches =
        FindCorrespondences(tree_, normals_, source, pose, max_sq, match_sq, range_sq, &stats);
    sys = BuildLinearSystem(tree_, normals_, matches, pose(2), options_.huber_m);
    result.iterations = iter + 1;
    if (sys.used < 3) break;
    const Eigen::Vector3d step = SolveStep(sys);
    if (!step.allFinite()) break;
    pose(0) += step(0);
    pose(1) += step(1);
    pose(2) = NormalizeAngle(pose(2) + step(2));
    // Coarse stage ends once updates fall below 100x the convergence thresholds.
    if (!fine && StepBelow(step, options_, 100.0)) {
      fine = true;
    } else if (fine && StepBelow(step, options_, 1.0)) {
      result.converged = true;
      break;
    }
  }
  result.target_from_source = Se2(pose(0), pose(1), pose(2));
  if (result.converged) {
    // The last step moved less than the convergence thresholds: its nearest neighbours give
    // the fitness and matched count at the final pose.
    result.num_matched = stats.matched;
    result.fitness_m2 =
        stats.count > 0 ? stats.sq_sum / stats.count : std::numeric_limits<double>::infinity();
  } else {
    result.fitness_m2 = Fitness(source, result.target_from_source, options_.max_correspondence_m,
                                &result.num_matched);
  }
  result.rms_line_residual_m =
      sys.weight_sum > 0 ? std::sqrt(sys.weighted_sq / sys.weight_sum) : 0.0;
  result.covariance = FitCovariance(sys, result.target_from_source, options_);
  // Symmetrized into a new matrix: `a = 0.5 * (a + a.transpose())` aliases in Eigen and
  // leaves a asymmetric in the last bit.
  const Eigen::Matrix3d information = result.covariance.inverse();
  result.information = 0.5 * (information + information.transpose());
  return result;
}

IcpResult MatchScans(const std::vector<Eigen::Vector2d>& target,
                     const std::vector<Eigen::Vector2d>& source, const Se2& guess,
                     const IcpOptions& options) {
  return IcpTarget(target, options).Align(source, guess);
}

}  // namespace rs
