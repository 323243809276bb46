#include "pipeline/core/align.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace rs {

Se2 AlignSe2(const std::vector<Eigen::Vector2d>& estimate,
             const std::vector<Eigen::Vector2d>& reference) {
  const size_t n = std::min(estimate.size(), reference.size());
  return AlignSe2Weighted(estimate, reference, std::vector<double>(n, 1.0));
}

Se2 AlignSe2Weighted(const std::vector<Eigen::Vector2d>& estimate,
                     const std::vector<Eigen::Vector2d>& reference,
                     const std::vector<double>& weights, bool rotate) {
  const size_t n = std::min({estimate.size(), reference.size(), weights.size()});
  double sum_w = 0.0;
  int positive = 0;
  Eigen::Vector2d mu_e = Eigen::Vector2d::Zero(), mu_r = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < n; ++k) {
    sum_w += weights[k];
    positive += weights[k] > 0.0;
    mu_e += weights[k] * estimate[k];
    mu_r += weights[k] * reference[k];
  }
  if (!(sum_w > 0.0) || (rotate && positive < 2)) return Se2::Identity();
  mu_e /= sum_w;
  mu_r /= sum_w;
  if (!rotate) return Se2(mu_r - mu_e, 0.0);
  Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();  // Cross-covariance, reference x estimate.
  for (size_t k = 0; k < n; ++k) {
    sigma += weights[k] * (reference[k] - mu_r) * (estimate[k] - mu_e).transpose();
  }
  sigma /= sum_w;
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d s = Eigen::Matrix2d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(1, 1) = -1.0;
  const Eigen::Matrix2d r = svd.matrixU() * s * svd.matrixV().transpose();
  const Eigen::Vector2d t = mu_r - r * mu_e;
  return Se2(t, std::atan2(r(1, 0), r(0, 0)));
}

}  // namespace rs
