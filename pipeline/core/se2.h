// SE(2) rigid transforms. One pose type for the whole pipeline.
//
// Naming rule: a transform that maps coordinates from frame B into frame A is
// called `a_from_b`, e.g. `world_from_robot`; a point expressed in frame A is
// `p_in_a`. Composition reads right to left:
//   world_from_sensor = world_from_robot * robot_from_sensor.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace rs {

constexpr double kPi = 3.14159265358979323846;

// Wraps an angle to [-pi, pi).
inline double NormalizeAngle(double angle_rad) {
  double a = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

class Se2 {
 public:
  Se2() = default;
  Se2(double x_m, double y_m, double theta_rad)
      : translation_(x_m, y_m), theta_rad_(NormalizeAngle(theta_rad)) {}
  Se2(const Eigen::Vector2d& translation_m, double theta_rad)
      : translation_(translation_m), theta_rad_(NormalizeAngle(theta_rad)) {}

  static Se2 Identity() { return Se2(); }

  double x() const { return translation_.x(); }
  double y() const { return translation_.y(); }
  // Heading, normalized to [-pi, pi).
  double theta() const { return theta_rad_; }
  const Eigen::Vector2d& translation() const { return translation_; }
  Eigen::Matrix2d rotation() const {
    const double c = std::cos(theta_rad_), s = std::sin(theta_rad_);
    Eigen::Matrix2d r;
    r << c, -s, s, c;
    return r;
  }

  Se2 Inverse() const {
    const double c = std::cos(theta_rad_), s = std::sin(theta_rad_);
    return Se2(-c * translation_.x() - s * translation_.y(),
               s * translation_.x() - c * translation_.y(), -theta_rad_);
  }

  // a_from_c = a_from_b * b_from_c.
  Se2 operator*(const Se2& b_from_c) const {
    return Se2(translation_ + rotation() * b_from_c.translation_, theta_rad_ + b_from_c.theta_rad_);
  }

  // p_in_a = a_from_b * p_in_b.
  Eigen::Vector2d operator*(const Eigen::Vector2d& p_in_b) const {
    return translation_ + rotation() * p_in_b;
  }

  // Tangent-space coordinates (v_x, v_y, omega) such that Exp(Log(T)) == T.
  Eigen::Vector3d Log() const;
  static Se2 Exp(const Eigen::Vector3d& tangent);

 private:
  Eigen::Vector2d translation_ = Eigen::Vector2d::Zero();
  double theta_rad_ = 0.0;
};

// a_from_b given world_from_a and world_from_b.
inline Se2 Between(const Se2& world_from_a, const Se2& world_from_b) {
  return world_from_a.Inverse() * world_from_b;
}

// Geodesic interpolation: alpha = 0 gives a, alpha = 1 gives b.
Se2 Interpolate(const Se2& a, const Se2& b, double alpha);

// Rotation part of the adjoint action, used to move covariances between frames.
Eigen::Matrix3d Adjoint(const Se2& t);

}  // namespace rs
