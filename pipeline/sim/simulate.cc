#include "pipeline/sim/simulate.h"

#include <algorithm>
#include <random>

#include "pipeline/sim/geometry.h"
#include "pipeline/sim/lidar_sim.h"
#include "pipeline/sim/odometry.h"
#include "pipeline/sim/radio_model.h"
#include "pipeline/sim/route.h"

namespace rs {

Campaign Simulate(const World& world, const SimulateOptions& options) {
  const uint64_t seed = static_cast<uint64_t>(options.seed);
  Campaign c;
  c.name = world.name;
  c.robot_from_lidar = world.lidar.robot_from_sensor;
  for (const Wall& w : world.walls) c.walls.push_back(w.segment);
  c.ground_truth = sim::SimulateGroundTruth(world.route);
  std::mt19937_64 odom_rng(sim::DeriveSeed(seed, "odometry"));
  c.odometry = sim::SimulateOdometry(c.ground_truth, world.odometry, &odom_rng);

  const sim::WallGrid grid(world.walls, 1.0);
  if (options.wifi) {
    c.radio = sim::SimulateRadio(Technology::kWifi, world.wifi, sim::WifiTransmitters(world, seed),
                                 grid, c.ground_truth, sim::DeriveSeed(seed, "wifi-scans"));
  }
  if (options.lte) {
    std::vector<RadioScan> lte =
        sim::SimulateRadio(Technology::kLte, world.lte, sim::LteTransmitters(world, seed), grid,
                           c.ground_truth, sim::DeriveSeed(seed, "lte-scans"));
    c.radio.insert(c.radio.end(), lte.begin(), lte.end());
  }
  std::stable_sort(c.radio.begin(), c.radio.end(),
                   [](const RadioScan& a, const RadioScan& b) { return a.t_s < b.t_s; });
  if (options.lidar) {
    c.scans = sim::SimulateLidar(grid, world.lidar, c.ground_truth, sim::DeriveSeed(seed, "lidar"));
  }
  return c;
}

}  // namespace rs
