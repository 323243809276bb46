#include "pipeline/eval/evaluate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "../io/test_util.h"
#include "pipeline/core/error.h"
#include "pipeline/io/json_util.h"

namespace rs {
namespace {

// The campaign summary of the fixture, as rs-parse writes it.
Json SummaryDoc() {
  Provenance p;
  p.tool = "test";
  Json s = NewDocument("radioslam.campaign_summary", 1, p);
  s["name"] = "corridor";
  s["duration_s"] = 10.0;
  s["ground_truth_length_m"] = 10.0;
  s["odometry_length_m"] = 10.2;
  s["wifi"] = {{"num_transmitters", 42}, {"transmitters_per_scan", 12.5}};
  s["lte"] = {{"num_transmitters", 7}, {"transmitters_per_scan", 3.25}};
  return s;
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
    WriteJsonFile(dir_ + "/campaign.json", SummaryDoc());
    inputs_.ground_truth = gt;
    inputs_.ground_truth_source = "gt.json";
    inputs_.summary = ReadCampaignSummary(dir_ + "/campaign.json");
    inputs_.trajectories = {{"wifi", "wifi.json", wifi}, {"odometry", "odo.json", odo}};
  }
  // The summary read back after `edit` of its JSON.
  CampaignSummary EditedSummary(const std::function<void(Json&)>& edit) {
    Json s = SummaryDoc();
    edit(s);
    WriteJsonFile(dir_ + "/edited.json", s);
    return ReadCampaignSummary(dir_ + "/edited.json");
  }
  std::string dir_;
  EvaluateInputs inputs_;
};

TEST_F(EvaluateTest, MetricsAndTable) {
  Provenance p;
  p.tool = "rs-evaluate";
  const EvaluateResult r = RunEvaluate(inputs_, EvaluateOptions{});
  ASSERT_EQ(r.trajectories.size(), 2u);
  EXPECT_EQ(r.trajectories[0].name, "odometry");  // The fixed order, not the input order.
  const Json m = MetricsJson(r, EvaluateOptions{}, p);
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
  const std::string table = TableMarkdown(r, EvaluateOptions{});
  EXPECT_NE(table.find("| corridor | 10.0 | 10 | 12.5 / 42 | 3.2 / 7 | 1.16 | 0.50 (+57 %) |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("WiFi SLAM error (m)"), std::string::npos);
  EXPECT_EQ(table.find("LTE SLAM error"), std::string::npos);  // Not given, no column.
  // The overlay draws the aligned estimates (align none: as given).
  const std::vector<OverlayTrack> tracks = OverlayTracks(r);
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[1].name, "wifi");
  EXPECT_NEAR(tracks[1].trajectory[3].world_from_robot.y(), 0.5, 1e-12);
  // Same inputs, same bytes.
  EXPECT_EQ(MetricsJson(RunEvaluate(inputs_, EvaluateOptions{}), EvaluateOptions{}, p).dump(),
            m.dump());
}

TEST_F(EvaluateTest, BadInputsAreInputErrors) {
  EXPECT_THROW(ParseNamedPath("radar=x.json"), InputError);
  EXPECT_THROW(ParseNamedPath("wifi"), InputError);
  EXPECT_THROW(ParseNamedPath("wifi="), InputError);
  EvaluateInputs twice = inputs_;
  twice.trajectories.push_back(twice.trajectories.front());
  EXPECT_THROW(RunEvaluate(twice, EvaluateOptions{}), InputError);
  EvaluateInputs empty = inputs_;
  empty.ground_truth.clear();
  EXPECT_THROW(RunEvaluate(empty, EvaluateOptions{}), InputError);
  WriteText(dir_ + "/bad.json",
            "{\"schema\": \"radioslam.campaign_summary\", \"schema_version\": 1}");
  EXPECT_THROW(ReadCampaignSummary(dir_ + "/bad.json"), InputError);
  EXPECT_THROW(EditedSummary([](Json& s) { s["lte"].erase("num_transmitters"); }), InputError);
  EvaluateOptions strict;
  strict.max_time_difference_s = 0.001;  // The WiFi poses are 0.01 s off the ground truth.
  try {
    RunEvaluate(inputs_, strict);
    FAIL() << "accepted a trajectory with no pose matched";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wifi.json"), std::string::npos) << e.what();
  }
  EvaluateOptions o;
  o.align = "sim3";
  EXPECT_THROW(o.Check(), OptionError);
}

TEST_F(EvaluateTest, PerSessionErrorsAndShareWithin) {
  // Two sessions: [0, 5) and [5, 10]. Odometry error 0.02 k: mean 0.49 m in the first
  // (k = 0..49) and 1.5 m in the second (k = 50..100); WiFi 0.5 m everywhere.
  inputs_.summary = EditedSummary([](Json& s) {
    s["sessions"] = {{{"name", "first"}, {"t_start_s", 0.0}},
                     {{"name", "second"}, {"t_start_s", 5.0}}};
  });
  EXPECT_EQ(inputs_.summary.session_starts_s, std::vector<double>{5.0});
  EvaluateOptions options;
  options.session_within_m = 1.0;
  const EvaluateResult r = RunEvaluate(inputs_, options);
  const Json m = MetricsJson(r, options, Provenance{});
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
  const std::string table = TableMarkdown(r, options);
  EXPECT_NE(table.find("odometry 1 / 2; wifi 2 / 2."), std::string::npos) << table;
  // A single-session campaign writes no per-session block.
  inputs_.summary = EditedSummary([](Json&) {});
  const Json single = MetricsJson(RunEvaluate(inputs_, options), options, Provenance{});
  EXPECT_FALSE(single["trajectories"]["wifi"].contains("sessions"));
  // Bad session entries name the field.
  try {
    EditedSummary([](Json& s) {
      s["sessions"] = {{{"name", "a"}, {"t_start_s", 0.0}}, {{"name", "b"}}};
    });
    FAIL() << "accepted a session without t_start_s";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t_start_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rs
