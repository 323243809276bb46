// Regression checks on the outputs of the whole pipeline on the sample worlds (the
// pipeline.small / pipeline.building ctest fixtures run `make pipeline` first). The
// thresholds are the acceptance criteria of Radio SLAM and Radio+LiDAR SLAM.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "pipeline/core/trajectory.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"

namespace rs {
namespace {

std::string Out(const std::string& world) {
  return std::string(RS_BINARY_DIR) + "/regression/" + world;
}

class Pipeline : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(Out(GetParam()) + "/eval/metrics.json")) {
      GTEST_SKIP() << "no pipeline output in " << Out(GetParam()) << " (run ctest so the pipeline."
                   << GetParam() << " fixture runs first)";
    }
    metrics_ = ReadJsonFile(Out(GetParam()) + "/eval/metrics.json");
  }
  double AteMean(const std::string& name) {
    return metrics_["trajectories"][name]["ate_m"]["mean"].get<double>();
  }
  Json metrics_;
};

TEST_P(Pipeline, RadioLiDarSlamIsAccurate) {
  const double odometry = AteMean("odometry"), lidar = AteMean("lidar");
  RecordProperty("lidar_ate_mean_m", std::to_string(lidar));
  EXPECT_LE(lidar, 0.25);
  EXPECT_LE(lidar, 0.10 * odometry);
}

TEST_P(Pipeline, OccupiedCellsLieOnTrueWalls) {
  const Json q = ReadJsonFile(Out(GetParam()) + "/map/map_quality.json");
  ASSERT_FALSE(q["maps"].empty());
  const Json& final_map = q["maps"][0];
  EXPECT_EQ(final_map["name"], "Radio+LiDAR SLAM");
  // The acceptance target of Radio+LiDAR SLAM (issue 4): at least 90 % of the occupied cells
  // within 0.10 m of a true wall. The measured shares: docs/results.md (`make results`).
  EXPECT_GE(final_map["occupied_near_wall_share"].get<double>(), 0.90);
}

// Every accepted LiDAR loop closure agrees with the ground truth (the relative pose of the
// true poses at its two scan times) within 0.2 m and 0.02 rad. Checked against the truth, not
// against the trajectory optimised from these same closures.
TEST_P(Pipeline, EveryAcceptedLidarLoopAgreesWithTheTruth) {
  const std::vector<Constraint> loops =
      ReadConstraintsJson(Out(GetParam()) + "/lidar/loops_lidar.json");
  const Trajectory truth = ReadTrajectoryJson(Out(GetParam()) + "/parsed/ground_truth.json");
  ASSERT_FALSE(loops.empty());
  double worst_m = 0.0, worst_rad = 0.0;
  for (const Constraint& c : loops) {
    const auto world_from_i = InterpolateAt(truth, c.t_i_s);
    const auto world_from_j = InterpolateAt(truth, c.t_j_s);
    ASSERT_TRUE(world_from_i && world_from_j);
    const Se2 error = c.i_from_j.Inverse() * Between(*world_from_i, *world_from_j);
    worst_m = std::max(worst_m, error.translation().norm());
    worst_rad = std::max(worst_rad, std::abs(error.theta()));
  }
  RecordProperty("worst_lidar_loop_error_m", std::to_string(worst_m));
  EXPECT_LE(worst_m, 0.2) << loops.size() << " loops";
  EXPECT_LE(worst_rad, 0.02) << loops.size() << " loops";
}

// The fused WiFi+LTE graph (section optimize_fused: a second stage from WiFi SLAM) is no
// worse than the better technology alone (issue 9 deliverable 5).
TEST_P(Pipeline, FusedRadioSlamNoWorseThanTheBetterTechnology) {
  EXPECT_LE(AteMean("fused"), std::min(AteMean("wifi"), AteMean("lte")));
}

INSTANTIATE_TEST_SUITE_P(SampleWorlds, Pipeline, ::testing::Values("small", "building"));

// Radio SLAM acceptance, on the building-scale world.
class BuildingRadio : public Pipeline {};

TEST_P(BuildingRadio, WifiSlamBeatsOdometryByFar) {
  const double odometry = AteMean("odometry"), wifi = AteMean("wifi");
  EXPECT_LE(wifi, 0.35 * odometry);
  EXPECT_LE(wifi, 4.0);
}

TEST_P(BuildingRadio, LteSlamBeatsOdometry) { EXPECT_LT(AteMean("lte"), AteMean("odometry")); }

// Distance falls as similarity rises: bin means are non-increasing within noise
// (two standard errors of the difference).
TEST_P(BuildingRadio, TrainedModelIsMonotone) {
  for (const char* tech : {"wifi", "lte"}) {
    const Json model = ReadJsonFile(Out(GetParam()) + "/radio/model_" + tech + ".json");
    double prev_mean = 0.0, prev_var = 0.0, prev_n = 0.0;
    int used = 0;
    for (const Json& bin : model["bins"]) {
      const double n = bin["count"].get<double>();
      if (n < 20) continue;
      const double mean = bin["mean_d_m"].get<double>(), var = bin["var_d_m2"].get<double>();
      if (used > 0) {
        const double se = std::sqrt(var / n + prev_var / prev_n);
        EXPECT_LE(mean, prev_mean + 2.0 * se) << tech << " bin at s=" << bin["s_lo"];
      }
      prev_mean = mean, prev_var = var, prev_n = n;
      ++used;
    }
    EXPECT_GE(used, 3) << tech;
  }
}

INSTANTIATE_TEST_SUITE_P(Building, BuildingRadio, ::testing::Values("building"));

}  // namespace
}  // namespace rs
