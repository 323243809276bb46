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
    c.radio =
        sim::SimulateRadio(Technology::kWifi, world.wifi, sim::WifiTransmitters(world, seed), grid,
                           c.ground_truth, sim::DeriveSeed(seed, "wifi-scans"), options.threads);
  }
  if (options.lte) {
    std::vector<RadioScan> lte =
        sim::SimulateRadio(Technology::kLte, world.lte, sim::LteTransmitters(world, seed), grid,
                           c.ground_truth, sim::DeriveSeed(seed, "lte-scans"), options.threads);
    c.radio.insert(c.radio.end(), lte.begin(), lte.end());
  }
  std::stable_sort(c.radio.begin(), c.radio.end(),
                   [](const RadioScan& a, const RadioScan& b) { return a.t_s < b.t_s; });
  if (options.lidar) {
    c.scans = sim::SimulateLidar(grid, world.lidar, c.ground_truth, sim::DeriveSeed(seed, "lidar"));
  }
  if (options.sessions > 1) {
    SplitIntoSessions(options.sessions, options.session_start_spread_m,
                      sim::DeriveSeed(seed, "sessions"), &c);
  }
  return c;
}

void SplitIntoSessions(int sessions, double spread_m, uint64_t seed, Campaign* c) {
  Trajectory& odometry = c->odometry;
  c->odometry_segment_starts_s.clear();
  c->session_names = {"session0"};
  if (sessions <= 1 || odometry.size() < 2) return;
  const double t0 = odometry.front().t_s;
  const double span_s = odometry.back().t_s - t0;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> position(-spread_m, spread_m), heading(-kPi, kPi);
  int session = 0;
  Se2 new_from_old;  // Session 0 keeps its frame.
  for (StampedPose& p : odometry) {
    const int k = std::min(sessions - 1, static_cast<int>((p.t_s - t0) / span_s * sessions));
    if (k != session && &p != &odometry.front()) {
      session = k;
      const Se2 start(position(rng), position(rng), heading(rng));
      new_from_old = start * p.world_from_robot.Inverse();
      c->odometry_segment_starts_s.push_back(p.t_s);
      c->session_names.push_back("session" + std::to_string(c->session_names.size()));
    }
    p.world_from_robot = new_from_old * p.world_from_robot;
  }
}

}  // namespace rs
