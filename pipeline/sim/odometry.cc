#include "pipeline/sim/odometry.h"

#include <cmath>

namespace rs {
namespace sim {

Trajectory SimulateOdometry(const Trajectory& gt, const OdometryParams& p, std::mt19937_64* rng) {
  Trajectory odom;
  if (gt.empty()) return odom;
  std::normal_distribution<double> normal(0.0, 1.0);
  Se2 odom_from_robot = gt.front().world_from_robot;
  odom.push_back({gt.front().t_s, odom_from_robot});
  double bias_rad_s = p.heading_bias_rad_s;
  for (size_t i = 1; i < gt.size(); ++i) {
    const double dt = gt[i].t_s - gt[i - 1].t_s;
    const Se2 rel = Between(gt[i - 1].world_from_robot, gt[i].world_from_robot);
    // Constant-twist motion: arc length s from the chord and the heading change.
    const double dtheta = rel.theta();
    const double chord = rel.translation().norm();
    const double half = dtheta / 2;
    double s = std::abs(half) > 1e-9 ? chord * half / std::sin(half) : chord;
    if (rel.x() < 0.0) s = -s;
    const double b = p.wheel_base_m;
    const double left = s - dtheta * b / 2, right = s + dtheta * b / 2;
    const double left_meas =
        p.left_scale * left + p.wheel_noise_m_per_sqrt_m * std::sqrt(std::abs(left)) * normal(*rng);
    const double right_meas = p.right_scale * right + p.wheel_noise_m_per_sqrt_m *
                                                          std::sqrt(std::abs(right)) * normal(*rng);
    bias_rad_s += p.heading_bias_walk_rad_s_per_sqrt_s * std::sqrt(dt) * normal(*rng);
    const double s_meas = (left_meas + right_meas) / 2;
    const double dtheta_meas = (right_meas - left_meas) / b + bias_rad_s * dt +
                               p.heading_noise_rad_per_sqrt_s * std::sqrt(dt) * normal(*rng);
    odom_from_robot = odom_from_robot * Se2::Exp(Eigen::Vector3d(s_meas, 0.0, dtheta_meas));
    odom.push_back({gt[i].t_s, odom_from_robot});
  }
  return odom;
}

}  // namespace sim
}  // namespace rs
