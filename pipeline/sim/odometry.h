// Wheel odometry of a differential-drive robot from the ground truth: each wheel's travel
// between samples is scaled by its encoder scale factor and perturbed by Gaussian noise
// growing with sqrt(distance); the heading additionally drifts by a gyro-like bias (constant
// plus random walk) and white noise. Integrated from the first ground-truth pose, so the
// odometry frame equals the world frame at t0.
#pragma once

#include <random>

#include "pipeline/core/types.h"
#include "pipeline/sim/world.h"

namespace rs {
namespace sim {

Trajectory SimulateOdometry(const Trajectory& ground_truth, const OdometryParams& params,
                            std::mt19937_64* rng);

}  // namespace sim
}  // namespace rs
