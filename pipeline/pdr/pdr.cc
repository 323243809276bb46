#include "pipeline/pdr/pdr.h"

#include <algorithm>
#include <cmath>

namespace rs {

void PdrOptions::Visit(FieldVisitor& v) {
  v.Field("lowpass_cutoff_hz", &lowpass_cutoff_hz, "accelerometer magnitude low-pass (Hz)");
  v.Field("step_min_peak_mps2", &step_min_peak_mps2, "step peak above gravity (m/s^2)");
  v.Field("step_min_swing_mps2", &step_min_swing_mps2, "step peak minus valley (m/s^2)");
  v.Field("step_min_interval_s", &step_min_interval_s, "minimum time between steps (s)");
  v.Field("weinberg_k", &weinberg_k, "Weinberg stride K: K * (a_max - a_min)^(1/4) (m)");
  v.Field("gyro_weight", &gyro_weight, "complementary filter weight of the gyroscope [0, 1]");
}

void PdrOptions::Check() const {
  Require(lowpass_cutoff_hz > 0.0, "lowpass_cutoff_hz", "must be > 0");
  Require(step_min_peak_mps2 >= 0.0, "step_min_peak_mps2", "must be >= 0");
  Require(step_min_swing_mps2 >= 0.0, "step_min_swing_mps2", "must be >= 0");
  Require(step_min_interval_s > 0.0, "step_min_interval_s", "must be > 0");
  Require(weinberg_k > 0.0, "weinberg_k", "must be > 0");
  Require(gyro_weight >= 0.0 && gyro_weight <= 1.0, "gyro_weight", "must be in [0, 1]");
}

double DeviceYaw(const Eigen::Quaterniond& world_from_device) {
  const Eigen::Vector3d forward = world_from_device * Eigen::Vector3d::UnitY();
  return std::atan2(forward.y(), forward.x());
}

std::vector<HeadingSample> FuseHeading(const std::vector<Vec3Sample>& gyroscope,
                                       const std::vector<QuatSample>& rotation,
                                       const PdrOptions& options) {
  std::vector<HeadingSample> out;
  if (rotation.empty()) return out;
  if (gyroscope.empty()) {
    for (const QuatSample& q : rotation) out.push_back({q.t_s, DeviceYaw(q.world_from_device)});
    return out;
  }
  size_t r = 0;  // Latest rotation sample at or before the gyroscope sample.
  double heading_rad = DeviceYaw(rotation.front().world_from_device);
  double prev_t_s = gyroscope.front().t_s;
  out.reserve(gyroscope.size());
  for (const Vec3Sample& g : gyroscope) {
    while (r + 1 < rotation.size() && rotation[r + 1].t_s <= g.t_s) ++r;
    const Eigen::Quaterniond& world_from_device = rotation[r].world_from_device;
    // Yaw rate: the component of the angular velocity about the world vertical.
    const double yaw_rate_rps = (world_from_device * g.v).z();
    const double dt_s = std::clamp(g.t_s - prev_t_s, 0.0, 0.5);
    prev_t_s = g.t_s;
    const double predicted_rad = heading_rad + yaw_rate_rps * dt_s;
    const double measured_rad = DeviceYaw(world_from_device);
    heading_rad = NormalizeAngle(predicted_rad + (1.0 - options.gyro_weight) *
                                                     NormalizeAngle(measured_rad - predicted_rad));
    out.push_back({g.t_s, heading_rad});
  }
  return out;
}

std::vector<PdrStep> DetectSteps(const std::vector<Vec3Sample>& accelerometer,
                                 const PdrOptions& options) {
  std::vector<PdrStep> steps;
  if (accelerometer.size() < 3) return steps;
  // Gravity as the mean magnitude, which also absorbs a scale bias of the sensor.
  double gravity_mps2 = 0.0;
  for (const Vec3Sample& a : accelerometer) gravity_mps2 += a.v.norm();
  gravity_mps2 /= accelerometer.size();
  // First-order low-pass: y += alpha (x - y), alpha = dt / (RC + dt).
  const double rc_s = 1.0 / (2.0 * kPi * options.lowpass_cutoff_hz);
  std::vector<double> filtered(accelerometer.size());
  filtered[0] = accelerometer[0].v.norm();
  for (size_t i = 1; i < accelerometer.size(); ++i) {
    const double dt_s = std::clamp(accelerometer[i].t_s - accelerometer[i - 1].t_s, 0.0, 0.5);
    const double alpha = dt_s / (rc_s + dt_s);
    filtered[i] = filtered[i - 1] + alpha * (accelerometer[i].v.norm() - filtered[i - 1]);
  }
  double valley_mps2 = filtered[0];
  double last_step_t_s = -1e300;
  for (size_t i = 1; i + 1 < filtered.size(); ++i) {
    valley_mps2 = std::min(valley_mps2, filtered[i]);
    const bool peak = filtered[i] > filtered[i - 1] && filtered[i] >= filtered[i + 1];
    if (!peak) continue;
    const double t_s = accelerometer[i].t_s;
    if (filtered[i] < gravity_mps2 + options.step_min_peak_mps2) continue;
    if (filtered[i] - valley_mps2 < options.step_min_swing_mps2) continue;
    if (t_s - last_step_t_s < options.step_min_interval_s) continue;
    PdrStep s;
    s.t_s = t_s;
    s.a_max_mps2 = filtered[i];
    s.a_min_mps2 = valley_mps2;
    s.stride_m = options.weinberg_k * std::pow(s.a_max_mps2 - s.a_min_mps2, 0.25);
    steps.push_back(s);
    last_step_t_s = t_s;
    valley_mps2 = filtered[i];
  }
  return steps;
}

double HeadingAt(const std::vector<HeadingSample>& headings, double t_s) {
  auto it = std::upper_bound(headings.begin(), headings.end(), t_s,
                             [](double t, const HeadingSample& h) { return t < h.t_s; });
  if (it == headings.begin()) return headings.front().heading_rad;
  return (it - 1)->heading_rad;
}

PdrResult RunPdr(const Ilc20Trace& trace, const PdrOptions& options) {
  PdrResult result;
  if (trace.accelerometer.empty() || trace.rotation.empty()) return result;
  const std::vector<HeadingSample> headings = FuseHeading(trace.gyroscope, trace.rotation, options);
  result.steps = DetectSteps(trace.accelerometer, options);
  const double t0_s = std::min(trace.accelerometer.front().t_s, trace.rotation.front().t_s);
  Eigen::Vector2d p_in_world = Eigen::Vector2d::Zero();
  result.trajectory.push_back({t0_s, Se2(p_in_world, HeadingAt(headings, t0_s))});
  for (PdrStep& s : result.steps) {
    s.heading_rad = HeadingAt(headings, s.t_s);
    p_in_world += s.stride_m * Eigen::Vector2d(std::cos(s.heading_rad), std::sin(s.heading_rad));
    if (s.t_s > result.trajectory.back().t_s) {
      result.trajectory.push_back({s.t_s, Se2(p_in_world, s.heading_rad)});
    }
  }
  return result;
}

}  // namespace rs
