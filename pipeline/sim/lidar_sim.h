// 2D LiDAR by ray casting the floor plan from the sensor pose at each scan time
// (Hokuyo UST-20LX-like by default): Gaussian range noise, random dropouts, no return
// beyond range_max_m. Ranges are rounded to millimetres, as lidar.txt stores them.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "pipeline/core/types.h"
#include "pipeline/sim/geometry.h"
#include "pipeline/sim/world.h"

namespace rs {
namespace sim {

// One scan at a given sensor pose.
LaserScan CastScan(const WallGrid& grid, const LidarParams& params, const Se2& world_from_sensor,
                   double t_s, std::mt19937_64* rng);

std::vector<LaserScan> SimulateLidar(const WallGrid& grid, const LidarParams& params,
                                     const Trajectory& ground_truth, uint64_t seed);

}  // namespace sim
}  // namespace rs
