// Multi-session campaign on the project's simulator: the small world's campaign split into
// sessions with unknown start poses (each later session's odometry moved by a random SE2) is
// placed from its radio closures and solved jointly; its error must stay within 1.2x of the
// same campaign as one session.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "../io/test_util.h"
#include "pipeline/core/align.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/graph/optimize.h"
#include "pipeline/io/formats.h"
#include "pipeline/radio/loops.h"
#include "pipeline/sim/simulate.h"

namespace rs {
namespace {

// Position rmse of `estimate` against the ground truth after one rigid alignment.
double AlignedRmse(const Trajectory& estimate, const Trajectory& truth) {
  std::vector<Eigen::Vector2d> est, ref;
  for (const StampedPose& p : estimate) {
    const auto t = InterpolateAt(truth, p.t_s);
    if (!t) continue;
    est.push_back(p.world_from_robot.translation());
    ref.push_back(t->translation());
  }
  const Se2 align = AlignSe2(est, ref);
  double sum = 0.0;
  for (size_t k = 0; k < est.size(); ++k) sum += (align * est[k] - ref[k]).squaredNorm();
  return std::sqrt(sum / std::max<size_t>(est.size(), 1));
}

// Runs loops + optimize on `odometry` (with session starts), as the stages do.
OptimizeResult Solve(const std::string& dir, const Campaign& c, const Trajectory& odometry,
                     const std::vector<double>& starts) {
  const radio::RadioModel model = radio::TrainRadioModel(c.radio, odometry, Technology::kWifi,
                                                         radio::TrainOptions(), "sim", starts);
  const radio::FingerprintSet set =
      radio::BuildFingerprints(c.radio, Technology::kWifi, model.fingerprint);
  const std::vector<Constraint> loops =
      radio::DetectRadioLoops(set, odometry, model, radio::RadioLoopOptions(), nullptr, starts);
  OptimizeInputs in;
  in.odometry = odometry;
  in.odometry_source = dir + "/odometry.json";
  in.segment_starts_s = starts;
  in.constraints = {{dir + "/wifi.json", loops}};
  return RunOptimize(in, OptimizeOptions());
}

TEST(MultiSession, SplitSmallWorldMergesWithinOnePointTwoOfOneSession) {
  const World world = LoadWorld(RS_SOURCE_DIR "/data/worlds/small.yaml");
  SimulateOptions sim;
  sim.lidar = false;
  sim.lte = false;
  const Campaign campaign = Simulate(world, sim);
  const std::string dir = TestDir();
  const OptimizeResult single = Solve(dir, campaign, campaign.odometry, {});
  const double single_m = AlignedRmse(single.trajectory, campaign.ground_truth);

  // Three sessions; sessions 1 and 2 start from random unknown poses (seeded).
  const Trajectory& odo = campaign.odometry;
  const std::vector<size_t> first = {odo.size() / 3, 2 * odo.size() / 3};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Trajectory split = odo;
  std::vector<double> starts;
  for (size_t s = 0; s < first.size(); ++s) {
    const Se2 offset(50.0 * u(rng), 50.0 * u(rng), kPi * u(rng));
    starts.push_back(odo[first[s]].t_s);
    const size_t end = s + 1 < first.size() ? first[s + 1] : odo.size();
    for (size_t k = first[s]; k < end; ++k) {
      split[k].world_from_robot = offset * odo[k].world_from_robot;
    }
  }
  const OptimizeResult joint = Solve(dir, campaign, split, starts);
  const double joint_m = AlignedRmse(joint.trajectory, campaign.ground_truth);
  std::printf("small world: one session %.2f m, three sessions with unknown starts %.2f m\n",
              single_m, joint_m);
  RecordProperty("single_session_rmse_m", std::to_string(single_m));
  RecordProperty("three_sessions_rmse_m", std::to_string(joint_m));
  ASSERT_EQ(joint.sessions.size(), 3u);
  for (const SessionSummary& s : joint.sessions) EXPECT_TRUE(s.placed) << "session " << s.index;
  EXPECT_EQ(joint.build.num_segment_gap_edges, 0);
  EXPECT_LT(joint_m, 1.2 * single_m);
  // The odometry as given (sessions at their random starts) is far off: the test can fail.
  EXPECT_GT(AlignedRmse(split, campaign.ground_truth), 3.0 * single_m);
}

}  // namespace
}  // namespace rs
