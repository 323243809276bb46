// Pedestrian dead reckoning from smartphone inertial sensors:
//   steps: peaks of the low-passed accelerometer magnitude (min peak height, min swing,
//          min interval between steps);
//   stride: Weinberg's model, stride_m = K * (a_max - a_min)^(1/4) over the step;
//   heading: complementary filter of the gyroscope's yaw rate about the world vertical and
//          the yaw of the rotation vector (device y axis projected on the ENU plane).
// The trajectory is in the ENU frame of the rotation vector (x east, y north), starting at
// the origin; headings are counter-clockwise from east.
#pragma once

#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"
#include "pipeline/io/ilc20.h"

namespace rs {

// Parameters of pedestrian dead reckoning (config group parse.ilc20.pdr).
struct PdrOptions {
  // Cut-off of the first-order low-pass on the accelerometer magnitude (Hz).
  double lowpass_cutoff_hz = 3.0;
  // A step is a peak of the filtered magnitude at least this far above gravity (m/s^2) ...
  double step_min_peak_mps2 = 0.6;
  // ... whose swing (peak minus the lowest value since the previous step) exceeds this (m/s^2).
  double step_min_swing_mps2 = 1.2;
  // Steps closer in time than this are one step (s).
  double step_min_interval_s = 0.3;
  // Weinberg stride model: stride_m = K * (a_max - a_min)^(1/4), a in m/s^2.
  double weinberg_k = 0.38;
  // Complementary filter: weight of the gyroscope-propagated heading against the rotation
  // vector's yaw at each sample (0: rotation vector only, 1: gyroscope only).
  double gyro_weight = 0.98;

  void Visit(FieldVisitor& v);
  void Check() const;
};

struct PdrStep {
  double t_s = 0.0;
  double stride_m = 0.0;
  double heading_rad = 0.0;
  double a_max_mps2 = 0.0;  // Filtered magnitude at the peak ...
  double a_min_mps2 = 0.0;  // ... and lowest value since the previous step.
};

struct HeadingSample {
  double t_s = 0.0;
  double heading_rad = 0.0;
};

// Yaw of the device's y axis (its "forward" when held in front) in the ENU frame (rad, CCW
// from east).
double DeviceYaw(const Eigen::Quaterniond& world_from_device);

// Complementary-filtered heading at every gyroscope sample (at every rotation sample when
// there is no gyroscope). Empty without rotation samples.
std::vector<HeadingSample> FuseHeading(const std::vector<Vec3Sample>& gyroscope,
                                       const std::vector<QuatSample>& rotation,
                                       const PdrOptions& options);

// Steps with Weinberg strides; heading left 0.
std::vector<PdrStep> DetectSteps(const std::vector<Vec3Sample>& accelerometer,
                                 const PdrOptions& options);

// Heading at t_s: the latest sample at or before t_s (the first sample before it).
double HeadingAt(const std::vector<HeadingSample>& headings, double t_s);

struct PdrResult {
  std::vector<PdrStep> steps;
  Trajectory trajectory;  // Pose at the first inertial sample, then one pose per step.
};

// Runs PDR on one trace. An empty trajectory when the trace has no accelerometer or
// rotation samples.
PdrResult RunPdr(const Ilc20Trace& trace, const PdrOptions& options);

}  // namespace rs
