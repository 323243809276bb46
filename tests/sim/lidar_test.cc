#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pipeline/core/trajectory.h"
#include "pipeline/sim/geometry.h"
#include "pipeline/sim/lidar_sim.h"
#include "pipeline/sim/route.h"
#include "pipeline/sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace rs {
namespace {

TEST(LidarTest, PointsLieOnTheWalls) {
  const World world = LoadWorld(WorldPath("small"));
  Trajectory gt = sim::SimulateGroundTruth(world.route);
  gt.resize(gt.size() / 4);  // 150 s of driving is enough.
  const sim::WallGrid grid(world.walls, 1.0);
  const auto scans = sim::SimulateLidar(grid, world.lidar, gt, 5);
  ASSERT_EQ(scans.size(), static_cast<size_t>(std::floor(gt.back().t_s * 2)) + 1);
  const double sigma = world.lidar.range_noise_m;
  size_t total = 0, within_3sigma = 0, within_6sigma = 0, beams = 0;
  for (const LaserScan& scan : scans) {
    ASSERT_EQ(scan.ranges_m.size(), 1081u);
    EXPECT_NEAR(scan.angle_min_rad, -135.0 * kPi / 180.0, 1e-12);
    EXPECT_NEAR(scan.angle_increment_rad, 0.25 * kPi / 180.0, 1e-12);
    beams += scan.ranges_m.size();
    const ScanPoints points = ToPoints(scan);
    const Se2 world_from_sensor = *InterpolateAt(gt, scan.t_s) * scan.robot_from_sensor;
    for (const Eigen::Vector2f& p : points.p_in_sensor) {
      const Eigen::Vector2d p_in_world = world_from_sensor * p.cast<double>();
      double d = std::numeric_limits<double>::infinity();
      for (const Wall& w : world.walls)
        d = std::min(d, sim::PointSegmentDistance(p_in_world, w.segment));
      ++total;
      within_3sigma += d <= 3 * sigma + 0.001;
      within_6sigma += d <= 6 * sigma + 0.001;
    }
  }
  // Indoors almost every beam returns; 1 % dropouts.
  EXPECT_GT(static_cast<double>(total) / beams, 0.9);
  EXPECT_LT(static_cast<double>(total) / beams, 0.995);
  EXPECT_GT(static_cast<double>(within_3sigma) / total, 0.99);
  EXPECT_EQ(within_6sigma, total);
}

TEST(LidarTest, RangesMatchTheGeometryOfASquareRoom) {
  // Sensor at the centre of a 10 m square room looking along +x: beam at 0 deg hits at 5 m,
  // beam at 45 deg at the corner (7.07 m); no noise, no dropouts.
  std::vector<Wall> walls;
  const std::vector<Eigen::Vector2d> c = {{-5, -5}, {5, -5}, {5, 5}, {-5, 5}};
  for (int k = 0; k < 4; ++k) walls.push_back({{c[k], c[(k + 1) % 4]}, 0.0});
  const sim::WallGrid grid(walls, 1.0);
  LidarParams p;
  p.range_noise_m = 0.0;
  p.dropout_probability = 0.0;
  std::mt19937_64 rng(1);
  const LaserScan scan = sim::CastScan(grid, p, Se2(0, 0, 0), 0.0, &rng);
  EXPECT_NEAR(scan.ranges_m[540], 5.0, 1e-3);
  EXPECT_NEAR(scan.ranges_m[540 + 180], 5.0 * std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(scan.ranges_m[0], 5.0 * std::sqrt(2.0), 1e-3);  // -135 deg: the corner.
  // Out of range: no return.
  p.range_max_m = 4.0;
  const LaserScan short_scan = sim::CastScan(grid, p, Se2(0, 0, 0), 0.0, &rng);
  EXPECT_EQ(short_scan.ranges_m[540], 0.0f);
}

}  // namespace
}  // namespace rs
