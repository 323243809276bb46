// Radio-seeded LiDAR loop closures on the simulated ring-corridor run (tests/lidar/ring_run.h).
#include <gtest/gtest.h>

#include <cstdio>

#include "pipeline/core/trajectory.h"
#include "pipeline/io/campaign.h"
#include "pipeline/io/formats.h"
#include "pipeline/lidar/lidar_loops.h"
#include "pipeline/lidar/lidar_odometry.h"
#include "tests/io/test_util.h"
#include "tests/lidar/ring_run.h"

namespace rs {
namespace {

using test::SimRun;
using test::TheRun;
using test::TruthBetween;

TEST(LidarLoopsTest, RadioSeededClosuresAreCorrect) {
  const SimRun& r = TheRun();
  const LidarOdometryResult odo = RunLidarOdometry(r.scans, r.odometry, LidarOdometryOptions());
  const LidarLoopsOptions options;
  const LidarLoopsResult loops =
      RunLidarLoops(r.scans, odo.keyframes, ScanPrepOptions(), r.radio, r.odometry, options);
  EXPECT_GT(loops.num_candidates, 20);
  EXPECT_GE(loops.num_accepted, 10);
  std::printf("loops: %d candidates, %d pass rule, %d accepted\n", loops.num_candidates,
              loops.num_pass_rule, loops.num_accepted);
  for (const Constraint& c : loops.constraints) {
    EXPECT_EQ(c.source, "lidar-loop");
    const Se2 err = Between(TruthBetween(r, c.t_i_s, c.t_j_s), c.i_from_j);
    EXPECT_LT(err.translation().norm(), 0.05) << c.t_i_s << " " << c.t_j_s;
    EXPECT_LT(std::abs(err.theta()), 0.01);
  }
  // Write the run for the stage executables (manual end-to-end runs).
  const std::string dir = TestDir();
  Provenance prov;
  prov.tool = "test";
  WriteScans(dir + "/scans.json", dir + "/scans.ply", r.scans, prov);
  WriteTrajectoryJson(dir + "/odometry.json", r.odometry, prov);
  WriteTrajectoryJson(dir + "/traj_wifi.json", r.radio, prov);
  WriteTrajectoryJson(dir + "/ground_truth.json", r.truth, prov);
  WriteWallsCsv(dir + "/walls.csv", test::RingCorridor());
}

}  // namespace
}  // namespace rs
