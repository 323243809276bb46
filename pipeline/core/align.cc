#include "pipeline/core/align.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace rs {

Se2 AlignSe2(const std::vector<Eigen::Vector2d>& estimate,
             const std::vector<Eigen::Vector2d>& reference) {
  const size_t n = std::min(estimate.size(), reference.size());
  if (n < 2) return Se2::Identity();
  Eigen::Vector2d mu_e = Eigen::Vector2d::Zero(), mu_r = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < n; ++k) {
    mu_e += estimate[k];
    mu_r += reference[k];
  }
  mu_e /= n;
  mu_r /= n;
  Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();  // Cross-covariance, reference x estimate.
  for (size_t k = 0; k < n; ++k) sigma += (reference[k] - mu_r) * (estimate[k] - mu_e).transpose();
  sigma /= n;
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d s = Eigen::Matrix2d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(1, 1) = -1.0;
  const Eigen::Matrix2d r = svd.matrixU() * s * svd.matrixV().transpose();
  const Eigen::Vector2d t = mu_r - r * mu_e;
  return Se2(t, std::atan2(r(1, 0), r(0, 0)));
}

}  // namespace rs
