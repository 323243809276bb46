#include "pipeline/eval/evaluate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../io/test_util.h"
#include "pipeline/core/error.h"
#include "pipeline/io/campaign.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"

namespace rs {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class EvaluateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = TestDir();
    Trajectory gt, odo, wifi;
    for (int k = 0; k <= 100; ++k) {
      const double t = 0.1 * k;
      gt.push_back({t, Se2(t, 0.0, 0.0)});
      odo.push_back({t, Se2(t, 0.2 * t, 0.0)});                       // Up to 2 m off at the end.
      if (k % 10 == 0) wifi.push_back({t + 0.01, Se2(t, 0.5, 0.0)});  // 0.5 m off, 0.01 s late.
    }
    Provenance p;
    p.tool = "test";
    WriteTrajectoryJson(dir_ + "/gt.json", gt, p);
    WriteTrajectoryJson(dir_ + "/odo.json", odo, p);
    WriteTrajectoryJson(dir_ + "/wifi.json", wifi, p);
    Json s = NewDocument("radioslam.campaign_summary", 1, p);
    s["name"] = "corridor";
    s["duration_s"] = 10.0;
    s["ground_truth_length_m"] = 10.0;
    s["odometry_length_m"] = 10.2;
    s["wifi"] = {{"num_transmitters", 42}, {"transmitters_per_scan", 12.5}};
    s["lte"] = {{"num_transmitters", 7}, {"transmitters_per_scan", 3.25}};
    WriteJsonFile(dir_ + "/campaign.json", s);
    WriteWallsCsv(dir_ + "/walls.csv", {{Eigen::Vector2d(0, -1), Eigen::Vector2d(10, -1)}});
    inputs_ = {dir_ + "/gt.json",
               dir_ + "/campaign.json",
               {ParseNamedPath("wifi=" + dir_ + "/wifi.json"),
                ParseNamedPath("odometry=" + dir_ + "/odo.json")},
               dir_ + "/walls.csv"};
    outputs_ = {dir_ + "/metrics.json", dir_ + "/table.md", dir_ + "/overlay.png", ""};
  }
  std::string dir_;
  EvaluateInputs inputs_;
  EvaluateOutputs outputs_;
};

TEST_F(EvaluateTest, WritesMetricsTableAndPlot) {
  Provenance p;
  p.tool = "rs-evaluate";
  RunEvaluate(inputs_, EvaluateOptions{}, p, outputs_);
  const Json m = ReadJsonFile(outputs_.metrics_path);
  EXPECT_EQ(m["schema"], "radioslam.metrics");
  EXPECT_EQ(m["schema_version"], 1);
  EXPECT_EQ(m["campaign"]["wifi"]["num_transmitters"], 42.0);
  const Json& wifi = m["trajectories"]["wifi"];
  EXPECT_EQ(wifi["num_matched"], 11);
  EXPECT_NEAR(wifi["ate_m"]["rmse"].get<double>(), 0.5, 1e-9);
  const Json& odo = m["trajectories"]["odometry"];
  EXPECT_EQ(odo["num_matched"], 101);
  // Odometry error 0.02 * k for k = 0..100: mean 1.0, rmse sqrt(0.0004 * 338350 / 101).
  EXPECT_NEAR(odo["ate_m"]["mean"].get<double>(), 1.0, 1e-9);
  const double odo_rmse = std::sqrt(0.0004 * 338350.0 / 101.0);
  EXPECT_NEAR(odo["ate_m"]["rmse"].get<double>(), odo_rmse, 1e-9);
  EXPECT_NEAR(wifi["improvement_over_odometry_pct"].get<double>(),
              100.0 * (odo_rmse - 0.5) / odo_rmse, 1e-9);
  EXPECT_FALSE(odo.contains("improvement_over_odometry_pct"));
  const std::string table = ReadAll(outputs_.table_path);
  EXPECT_NE(table.find("| corridor | 10.0 | 10 | 12.5 / 42 | 3.2 / 7 | 1.16 | 0.50 (+57 %) |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("WiFi SLAM error (m)"), std::string::npos);
  EXPECT_EQ(table.find("LTE SLAM error"), std::string::npos);  // Not given, no column.
  EXPECT_GT(std::filesystem::file_size(outputs_.plot_path), 1000u);
  // Same inputs, same bytes.
  const std::string first = ReadAll(outputs_.metrics_path);
  RunEvaluate(inputs_, EvaluateOptions{}, p, outputs_);
  EXPECT_EQ(ReadAll(outputs_.metrics_path), first);
}

TEST_F(EvaluateTest, BadInputsAreInputErrors) {
  EXPECT_THROW(ParseNamedPath("radar=x.json"), InputError);
  EXPECT_THROW(ParseNamedPath("wifi"), InputError);
  EXPECT_THROW(ParseNamedPath("wifi="), InputError);
  EvaluateInputs twice = inputs_;
  twice.trajectories.push_back(twice.trajectories.front());
  EXPECT_THROW(RunEvaluate(twice, EvaluateOptions{}, Provenance{}, outputs_), InputError);
  WriteText(dir_ + "/bad.json",
            "{\"schema\": \"radioslam.campaign_summary\", \"schema_version\": 1}");
  EvaluateInputs bad = inputs_;
  bad.campaign_summary_path = dir_ + "/bad.json";
  EXPECT_THROW(RunEvaluate(bad, EvaluateOptions{}, Provenance{}, outputs_), InputError);
  EvaluateOptions strict;
  strict.max_time_difference_s = 0.001;  // The WiFi poses are 0.01 s off the ground truth.
  EXPECT_THROW(RunEvaluate(inputs_, strict, Provenance{}, outputs_), InputError);
  EvaluateOptions o;
  o.align = "sim3";
  EXPECT_THROW(o.Check(), OptionError);
}

TEST_F(EvaluateTest, PerSessionErrorsAndShareWithin) {
  // Two sessions: [0, 5) and [5, 10]. Odometry error 0.02 k: mean 0.49 m in the first
  // (k = 0..49) and 1.5 m in the second (k = 50..100); WiFi 0.5 m everywhere.
  Json s = ReadJsonFile(dir_ + "/campaign.json");
  s["sessions"] = {{{"name", "first"}, {"t_start_s", 0.0}},
                   {{"name", "second"}, {"t_start_s", 5.0}}};
  WriteJsonFile(dir_ + "/campaign.json", s);
  EvaluateOptions options;
  options.session_within_m = 1.0;
  outputs_.session_plot_path = dir_ + "/sessions.png";
  RunEvaluate(inputs_, options, Provenance{}, outputs_);
  const Json m = ReadJsonFile(outputs_.metrics_path);
  EXPECT_EQ(m["campaign"]["num_sessions"], 2);
  const Json& odo = m["trajectories"]["odometry"]["sessions"];
  EXPECT_EQ(odo["num_scored"], 2);
  EXPECT_EQ(odo["num_within"], 1);
  EXPECT_DOUBLE_EQ(odo["share_within"].get<double>(), 0.5);
  ASSERT_EQ(odo["list"].size(), 2u);
  EXPECT_EQ(odo["list"][0]["name"], "first");
  EXPECT_EQ(odo["list"][0]["num_poses"], 50);
  EXPECT_NEAR(odo["list"][0]["ate_m"]["mean"].get<double>(), 0.49, 1e-9);
  EXPECT_NEAR(odo["list"][1]["ate_m"]["mean"].get<double>(), 1.5, 1e-9);
  EXPECT_NEAR(odo["list"][0]["length_m"].get<double>(), std::hypot(4.9, 0.98), 1e-9);
  const Json& wifi = m["trajectories"]["wifi"]["sessions"];
  EXPECT_EQ(wifi["num_within"], 2);
  EXPECT_EQ(wifi["list"][0]["num_poses"], 5);
  EXPECT_EQ(wifi["list"][1]["num_poses"], 6);
  EXPECT_NEAR(wifi["list"][1]["ate_m"]["rmse"].get<double>(), 0.5, 1e-9);
  const std::string table = ReadAll(outputs_.table_path);
  EXPECT_NE(table.find("odometry 1 / 2; wifi 2 / 2."), std::string::npos) << table;
  EXPECT_GT(std::filesystem::file_size(dir_ + "/sessions.png"), 1000u);
  // A single-session campaign writes no per-session block.
  s.erase("sessions");
  WriteJsonFile(dir_ + "/campaign.json", s);
  RunEvaluate(inputs_, options, Provenance{}, outputs_);
  EXPECT_FALSE(ReadJsonFile(outputs_.metrics_path)["trajectories"]["wifi"].contains("sessions"));
  // Bad session entries name the field.
  s["sessions"] = {{{"name", "a"}, {"t_start_s", 0.0}}, {{"name", "b"}}};
  WriteJsonFile(dir_ + "/campaign.json", s);
  try {
    RunEvaluate(inputs_, options, Provenance{}, outputs_);
    FAIL() << "accepted a session without t_start_s";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t_start_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rs
