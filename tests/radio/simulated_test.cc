// End-to-end radio chain on the project's simulator (pipeline/sim): train on the simulated
// odometry, detect closures, and check them against the simulated ground truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pipeline/core/trajectory.h"
#include "pipeline/radio/loops.h"
#include "pipeline/sim/simulate.h"

namespace rs::radio {
namespace {

TEST(SimulatedWorld, WifiClosuresMatchGroundTruth) {
  const World world = LoadWorld(RS_SOURCE_DIR "/data/worlds/small.yaml");
  SimulateOptions sim;
  sim.lidar = false;
  const Campaign campaign = Simulate(world, sim);
  const RadioModel model =
      TrainRadioModel(campaign.radio, campaign.odometry, Technology::kWifi, TrainOptions(), "sim");
  ASSERT_GE(model.lookup.size(), 3u);
  std::printf("model mean at s = 0.5, 0.8, 0.97: %.2f %.2f %.2f m\n", model.Mean(0.5),
              model.Mean(0.8), model.Mean(0.97));
  EXPECT_LT(model.Mean(0.97), model.Mean(0.5) - 3.0);
  const FingerprintSet set =
      BuildFingerprints(campaign.radio, Technology::kWifi, model.fingerprint);
  RadioLoopOptions options;  // Defaults: similarity > 0.9, thinned.
  RadioLoopStats stats;
  const auto loops = DetectRadioLoops(set, campaign.odometry, model, options, &stats);
  ASSERT_GT(loops.size(), 50u);
  std::vector<double> errors;
  int within = 0, far = 0;
  for (const Constraint& c : loops) {
    const double d = (InterpolateAt(campaign.ground_truth, c.t_i_s)->translation() -
                      InterpolateAt(campaign.ground_truth, c.t_j_s)->translation())
                         .norm();
    errors.push_back(std::abs(d - c.distance_m));
    within += errors.back() < 3.0 * c.sigma_m;
    far += d > 20.0;
  }
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2];
  std::printf(
      "simulated small world: %zu closures (of %lld examined), median |d - mu| %.2f m, "
      "%.1f%% within 3 sigma, %d farther than 20 m\n",
      loops.size(), stats.candidates_examined, median, 100.0 * within / loops.size(), far);
  EXPECT_LT(median, 2.5);
  EXPECT_GT(within, 0.9 * loops.size());
  EXPECT_LT(far, 0.01 * loops.size());
}

}  // namespace
}  // namespace rs::radio
