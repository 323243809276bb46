// Radio-seeded LiDAR loop closures on the simulated ring-corridor run (tests/lidar/ring_run.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "pipeline/core/error.h"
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

TEST(LidarLoopsTest, GlobalSearchClosesLoopsFromTheDriftedOdometry) {
  const SimRun& r = TheRun();
  const LidarOdometryResult odo = RunLidarOdometry(r.scans, r.odometry, LidarOdometryOptions());
  // Seeded by the drifting odometry instead of radio (LoopSeed::kNoRadio, as --radio none),
  // the global search alone: the growing-window candidates are off, and global_stride (with
  // radio) is 0, so that only global_stride_without_radio can close loops.
  LidarLoopsOptions options;
  options.max_candidate_distance_m = 0.01;
  options.max_window_growth_m = 0.0;
  options.global_stride = 0;
  options.global_stride_without_radio = 2;
  const LidarLoopsResult loops = RunLidarLoops(r.scans, odo.keyframes, ScanPrepOptions(),
                                               r.odometry, r.odometry, options, LoopSeed::kNoRadio);
  std::printf("global: %d searched, %d found, %d accepted (of %d)\n", loops.num_global,
              loops.num_global_found, loops.num_global_accepted, loops.num_accepted);
  EXPECT_GE(loops.num_global_accepted, 15);
  for (const Constraint& c : loops.constraints) {
    const Se2 err = Between(TruthBetween(r, c.t_i_s, c.t_j_s), c.i_from_j);
    EXPECT_LT(err.translation().norm(), 0.05) << c.t_i_s << " " << c.t_j_s;
    EXPECT_LT(std::abs(err.theta()), 0.01);
  }
}

TEST(LidarLoopsTest, GlobalSearchRunsWhereTheWindowSearchTriedThePair) {
  const SimRun& r = TheRun();
  const LidarOdometryResult odo = RunLidarOdometry(r.scans, r.odometry, LidarOdometryOptions());
  // The growing window and the global search both seeded by the drifting odometry: the window
  // picks, per keyframe j, the same nearest earlier keyframe i that the global search centres
  // its first submap on. The submap search is another test of that pair (eleven scans, a wider
  // window), so it must still run: on CARMEN aces without radio it alone closes the start area
  // to its revisit (3.5 m of chain drift, where the nearest keyframe by seed is the wrong one).
  LidarLoopsOptions options;
  options.global_stride_without_radio = 2;
  LidarLoopsOptions global_only = options;
  global_only.max_candidate_distance_m = 0.01;
  global_only.max_window_growth_m = 0.0;
  const LidarLoopsResult both = RunLidarLoops(r.scans, odo.keyframes, ScanPrepOptions(), r.odometry,
                                              r.odometry, options, LoopSeed::kNoRadio);
  const LidarLoopsResult alone =
      RunLidarLoops(r.scans, odo.keyframes, ScanPrepOptions(), r.odometry, r.odometry, global_only,
                    LoopSeed::kNoRadio);
  std::printf(
      "window + global: %d window candidates, %d submaps searched, %d global accepted; "
      "global alone: %d searched, %d accepted\n",
      both.num_candidates, both.num_global, both.num_global_accepted, alone.num_global,
      alone.num_global_accepted);
  EXPECT_GT(both.num_candidates, 20);
  EXPECT_EQ(both.num_global, alone.num_global);
  EXPECT_GE(both.num_global_accepted, 10);
  for (const Constraint& c : both.constraints) {
    const Se2 err = Between(TruthBetween(r, c.t_i_s, c.t_j_s), c.i_from_j);
    EXPECT_LT(err.translation().norm(), 0.05) << c.t_i_s << " " << c.t_j_s;
  }
}

// Max translation error (m) of the accepted closures against the truth.
double WorstClosureError(const SimRun& r, const LidarLoopsResult& loops) {
  double worst_m = 0.0;
  for (const Constraint& c : loops.constraints) {
    worst_m = std::max(worst_m,
                       Between(TruthBetween(r, c.t_i_s, c.t_j_s), c.i_from_j).translation().norm());
  }
  return worst_m;
}

TEST(LidarLoopsTest, ChainSeedOnlyAddsAndRadioVetoesItsAliases) {
  const SimRun& r = TheRun();
  const LidarOdometryResult odo = RunLidarOdometry(r.scans, r.odometry, LidarOdometryOptions());
  // Every heading in the global search: the symmetric ring aliases (tests/lidar/ring_run.h).
  LidarLoopsOptions options;
  options.global_search.angular_window_rad = kPi;
  options.global_stride_without_radio = 2;
  options.chain_seed = true;
  // The drifting odometry as the ICP chain's seed, alone (as RADIO=0): aliased closures pass.
  const LidarLoopsResult chain_only =
      RunLidarLoops(r.scans, odo.keyframes, ScanPrepOptions(), r.odometry, r.odometry, options,
                    LoopSeed::kNoRadio);
  const LidarLoopsResult radio_only =
      RunLidarLoops(r.scans, odo.keyframes, ScanPrepOptions(), r.radio, r.odometry, options);
  const LidarLoopsResult both = RunLidarLoops(
      r.scans, odo.keyframes, ScanPrepOptions(),
      LoopSeeds(r.radio, LoopSeed::kRadio, &r.odometry, options), r.odometry, options);
  std::printf(
      "chain only: %d accepted, worst %.2f m; radio only: %d; both: %d (%d vetoed), worst "
      "%.2f m\n",
      chain_only.num_accepted, WorstClosureError(r, chain_only), radio_only.num_accepted,
      both.num_accepted, both.num_radio_vetoed, WorstClosureError(r, both));
  EXPECT_GT(WorstClosureError(r, chain_only), 1.0);
  EXPECT_GT(both.num_radio_vetoed, 0);
  EXPECT_LT(WorstClosureError(r, both), 0.05);
  EXPECT_GE(both.num_accepted, radio_only.num_accepted);
  // Without the chain (chain_seed false) the union is the radio-seeded search.
  options.chain_seed = false;
  EXPECT_EQ(LoopSeeds(r.radio, LoopSeed::kRadio, &r.odometry, options).size(), 1u);
}

TEST(LidarLoopsTest, RadioFlagSelectsTheGlobalStride) {
  EXPECT_EQ(ParseLoopSeed("used"), LoopSeed::kRadio);
  EXPECT_EQ(ParseLoopSeed("none"), LoopSeed::kNoRadio);
  EXPECT_THROW(ParseLoopSeed("maybe"), InputError);
  LidarLoopsOptions options;
  options.global_stride = 0;
  options.global_stride_without_radio = 3;
  EXPECT_EQ(EffectiveGlobalStride(options, LoopSeed::kRadio), 0);
  EXPECT_EQ(EffectiveGlobalStride(options, LoopSeed::kNoRadio), 3);
}

}  // namespace
}  // namespace rs
