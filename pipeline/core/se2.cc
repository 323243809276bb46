#include "pipeline/core/se2.h"

namespace rs {
namespace {

// (sin t)/t and (1 - cos t)/t with Taylor expansions near zero.
void SinCosTerms(double t, double* a, double* b) {
  if (std::abs(t) < 1e-6) {
    *a = 1.0 - t * t / 6.0;
    *b = t / 2.0 - t * t * t / 24.0;
  } else {
    *a = std::sin(t) / t;
    *b = (1.0 - std::cos(t)) / t;
  }
}

}  // namespace

Se2 Se2::Exp(const Eigen::Vector3d& tangent) {
  double a, b;
  SinCosTerms(tangent.z(), &a, &b);
  const double x = a * tangent.x() - b * tangent.y();
  const double y = b * tangent.x() + a * tangent.y();
  return Se2(x, y, tangent.z());
}

Eigen::Vector3d Se2::Log() const {
  double a, b;
  SinCosTerms(theta_rad_, &a, &b);
  // Invert V = [[a, -b], [b, a]].
  const double det = a * a + b * b;
  const double vx = (a * translation_.x() + b * translation_.y()) / det;
  const double vy = (-b * translation_.x() + a * translation_.y()) / det;
  return Eigen::Vector3d(vx, vy, theta_rad_);
}

Se2 Interpolate(const Se2& a, const Se2& b, double alpha) {
  return a * Se2::Exp(alpha * Between(a, b).Log());
}

Eigen::Matrix3d Adjoint(const Se2& t) {
  Eigen::Matrix3d adj = Eigen::Matrix3d::Identity();
  adj.topLeftCorner<2, 2>() = t.rotation();
  adj(0, 2) = t.y();
  adj(1, 2) = -t.x();
  return adj;
}

}  // namespace rs
