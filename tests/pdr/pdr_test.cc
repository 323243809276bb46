#include "pipeline/pdr/pdr.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "pipeline/core/error.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/io/config.h"
#include "pipeline/pdr/ilc_campaign.h"

namespace rs {
namespace {

const std::string kFloorDir = RS_SOURCE_DIR "/../shared/datasets/ilc20-site1-F1";

Eigen::Quaterniond Yaw(double yaw_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
}

// A walker at 2 steps/s along heading `heading_rad` (device y axis), phone flat.
Ilc20Trace SyntheticWalk(double duration_s, double heading_rad, double swing_mps2,
                         double t0_s = 100.0) {
  Ilc20Trace t;
  const double yaw_rad = heading_rad - kPi / 2;  // Device y axis = x axis rotated by +90 deg.
  for (int i = 0; i * 0.02 <= duration_s; ++i) {
    const double t_s = t0_s + i * 0.02;
    const double a_mps2 = 9.81 + 0.5 * swing_mps2 * std::sin(2.0 * kPi * 2.0 * t_s);
    t.accelerometer.push_back({t_s, Eigen::Vector3d(0.0, 0.0, a_mps2)});
    t.gyroscope.push_back({t_s, Eigen::Vector3d::Zero()});
    t.rotation.push_back({t_s, Yaw(yaw_rad)});
  }
  return t;
}

TEST(Pdr, DeviceYawIsTheHeadingOfTheDeviceYAxis) {
  EXPECT_NEAR(DeviceYaw(Eigen::Quaterniond::Identity()), kPi / 2, 1e-12);  // North.
  EXPECT_NEAR(DeviceYaw(Yaw(-kPi / 2)), 0.0, 1e-12);                       // East.
  // Tilting the phone about its x axis (pitch) keeps the heading.
  const Eigen::Quaterniond tilted = Yaw(0.3) * Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(DeviceYaw(tilted), kPi / 2 + 0.3, 1e-12);
}

TEST(Pdr, StepsStridesAndHeadingOfASyntheticWalk) {
  PdrOptions o;
  const double heading_rad = 0.7;
  const Ilc20Trace walk = SyntheticWalk(10.0, heading_rad, 4.0);
  const PdrResult r = RunPdr(walk, o);
  // 2 Hz for 10 s: 20 peaks, minus the first while the low-pass settles.
  EXPECT_GE(r.steps.size(), 19u);
  EXPECT_LE(r.steps.size(), 20u);
  // Weinberg: the 3 Hz low-pass attenuates the 2 Hz swing (|H| = 0.83), so
  // stride = K * (0.83 * 4)^(1/4) with the valley-to-peak of the filtered signal.
  const double expected_m = o.weinberg_k * std::pow(4.0 / std::sqrt(1.0 + 4.0 / 9.0), 0.25);
  EXPECT_NEAR(r.steps[5].stride_m, expected_m, 0.02);
  const Se2& end = r.trajectory.back().world_from_robot;
  EXPECT_NEAR(std::atan2(end.y(), end.x()), heading_rad, 1e-6);
  EXPECT_NEAR(end.theta(), heading_rad, 1e-6);
  // No swing, no steps.
  EXPECT_TRUE(RunPdr(SyntheticWalk(10.0, 0.0, 0.2), o).steps.empty());
}

TEST(Pdr, GyroscopeCarriesHeadingThroughACompassGlitch) {
  PdrOptions o;
  o.gyro_weight = 0.99;
  std::vector<Vec3Sample> gyro;
  std::vector<QuatSample> rot;
  for (int i = 0; i < 500; ++i) {  // Standing still, compass glitches by 45 deg for 1 s.
    const double t_s = i * 0.02;
    gyro.push_back({t_s, Eigen::Vector3d::Zero()});
    rot.push_back({t_s, Yaw(i >= 200 && i < 250 ? kPi / 4 : 0.0)});
  }
  const std::vector<HeadingSample> fused = FuseHeading(gyro, rot, o);
  o.gyro_weight = 0.0;
  const std::vector<HeadingSample> compass = FuseHeading(gyro, rot, o);
  EXPECT_NEAR(compass[249].heading_rad, 0.75 * kPi, 1e-9);
  // The filter follows 1 - 0.99^50 = 0.39 of the glitch.
  EXPECT_NEAR(fused[249].heading_rad - kPi / 2, 0.395 * kPi / 4, 0.01);
  EXPECT_NEAR(fused[499].heading_rad, kPi / 2, 0.05);
}

TEST(IlcCampaign, ChainAndFirstWaypointAnchoring) {
  Ilc20Trace a = SyntheticWalk(10.0, 0.0, 4.0, 100.0);
  a.name = "a";
  a.waypoints = {{100.0, {10.0, 10.0}}, {110.0, {20.0, 10.0}}};
  a.wifi = {{105.0, Technology::kWifi, "a", {{"aa:00:00:00:00:01", -60.0}}}};
  Ilc20Trace b = SyntheticWalk(10.0, kPi / 2, 4.0, 200.0);
  b.name = "b";
  b.waypoints = {{200.0, {50.0, 50.0}}, {210.0, {50.0, 60.0}}};
  b.wifi = {{201.0, Technology::kWifi, "b", {{"aa:00:00:00:00:01", -70.0}}}};
  IlcCampaignOptions o;
  const IlcCampaign chained = BuildIlcCampaign({a, b}, "two", o);
  ASSERT_EQ(chained.odometry_per_trace.size(), 2u);
  const Trajectory& seg_a = chained.odometry_per_trace[0];
  const Trajectory& seg_b = chained.odometry_per_trace[1];
  EXPECT_NEAR(seg_a.front().world_from_robot.translation().norm(), 0.0, 1e-12);
  EXPECT_NEAR(
      (seg_b.front().world_from_robot.translation() - seg_a.back().world_from_robot.translation())
          .norm(),
      0.0, 1e-12);
  EXPECT_EQ(chained.campaign.odometry.size(), seg_a.size() + seg_b.size());
  EXPECT_TRUE(IsTimeSorted(chained.campaign.odometry));
  // Trace b starts a new odometry segment: the step from a's end was not walked.
  EXPECT_EQ(chained.campaign.odometry_segment_starts_s, std::vector<double>{seg_b.front().t_s});
  // Each trace is a session named by its file.
  EXPECT_EQ(chained.campaign.session_names, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(chained.campaign.radio.size(), 2u);
  EXPECT_EQ(chained.campaign.radio[1].device, "b");
  // Ground truth only inside each trace's waypoint span, heading along the segment.
  EXPECT_TRUE(IsTimeSorted(chained.campaign.ground_truth));
  for (const StampedPose& p : chained.campaign.ground_truth) {
    EXPECT_TRUE((p.t_s >= 100.0 && p.t_s <= 110.0) || (p.t_s >= 200.0 && p.t_s <= 210.0));
    EXPECT_NEAR(p.world_from_robot.theta(), p.t_s < 150.0 ? 0.0 : kPi / 2, 1e-12);
  }
  o.anchor = "first_waypoint";
  const IlcCampaign anchored = BuildIlcCampaign({a, b}, "two", o);
  EXPECT_NEAR(anchored.odometry_per_trace[1].front().world_from_robot.x(), 50.0, 1e-9);
  EXPECT_NEAR(anchored.odometry_per_trace[1].front().world_from_robot.y(), 50.0, 1e-9);
  // Both walks agree with their waypoints' directions: the fitted rotation is ~0.
  EXPECT_NEAR(anchored.odometry_per_trace[1].back().world_from_robot.theta(), kPi / 2, 1e-6);
}

// PDR error against the waypoints of the shared floor, with the defaults: the per-trace,
// chained and first-waypoint bounds sit a margin above what the defaults give (the PDR rows of
// docs/results.md are the campaign figures).
TEST(Pdr, SharedFloorErrorBounds) {
  if (!std::filesystem::exists(kFloorDir)) GTEST_SKIP() << "no shared dataset at " << kFloorDir;
  const std::vector<Ilc20Trace> traces = ReadIlc20Floor(kFloorDir, Ilc20Options());
  IlcCampaignOptions o;
  const IlcCampaign chained = BuildIlcCampaign(traces, "F1", o);
  double sum_mean_m = 0.0, sum_rmse_m = 0.0, length_m = 0.0, truth_length_m = 0.0;
  int n = 0;
  for (size_t k = 0; k < traces.size(); ++k) {
    const PdrError e = TracePdrError(chained.pdr[k].trajectory, traces[k].waypoints);
    if (e.num_poses < 2) continue;
    sum_mean_m += e.mean_m;
    sum_rmse_m += e.rmse_m;
    length_m += e.length_m;
    truth_length_m += e.truth_length_m;
    ++n;
  }
  EXPECT_EQ(n, 106);
  EXPECT_LT(sum_mean_m / n, 1.7);
  EXPECT_LT(sum_rmse_m / n, 1.9);
  EXPECT_NEAR(length_m / truth_length_m, 0.99, 0.05);
  EXPECT_LT(CampaignPdrError(chained, traces).mean_m, 65.0);
  o.anchor = "first_waypoint";
  const IlcCampaign anchored = BuildIlcCampaign(traces, "F1", o);
  EXPECT_LT(CampaignPdrError(anchored, traces).mean_m, 4.6);
  EXPECT_TRUE(IsTimeSorted(anchored.campaign.odometry));
  EXPECT_TRUE(IsTimeSorted(anchored.campaign.ground_truth));
}

// The parse stage's options: one section whose group ilc20 holds the reader's key (io) and the
// campaign assembly's (pdr), with the keys, values and error keys of a single struct.
TEST(ParseStageOptions, OneIlc20GroupAcrossTheLayers) {
  ParseStageOptions o;
  LoadConfigSectionFromString(
      "parse:\n  format: ilc20\n  ilc20:\n    wifi_max_age_s: 1.5\n    anchor: first_waypoint\n"
      "    pdr:\n      weinberg_k: 0.5\n  rosbag:\n    scan_topic: /laser\n",
      "test.yaml", "parse", [&](FieldVisitor& v) { o.Visit(v); });
  EXPECT_EQ(o.read.format, "ilc20");
  EXPECT_EQ(o.read.ilc20.wifi_max_age_s, 1.5);
  EXPECT_EQ(o.ilc20.anchor, "first_waypoint");
  EXPECT_EQ(o.ilc20.pdr.weinberg_k, 0.5);
  EXPECT_EQ(o.ilc20.pdr.gyro_weight, PdrOptions().gyro_weight);
  EXPECT_EQ(o.read.rosbag.scan_topic, "/laser");
  // The keys in visiting order (the order of configs/default.yaml): the group ilc20 once,
  // between carmen and rosbag, the reader's key first.
  struct Keys : FieldVisitor {
    void Field(const char* k, double*, const char*) override { Add(k); }
    void Field(const char* k, int*, const char*) override { Add(k); }
    void Field(const char* k, bool*, const char*) override { Add(k); }
    void Field(const char* k, std::string*, const char*) override { Add(k); }
    void Field(const char* k, std::vector<double>*, const char*) override { Add(k); }
    void Field(const char* k, std::vector<std::string>*, const char*) override { Add(k); }
    void BeginGroup(const char* k, const char*) override {
      groups.push_back(k);
      prefix += std::string(k) + ".";
    }
    void EndGroup() override { prefix.erase(prefix.rfind('.', prefix.size() - 2) + 1); }
    void Add(const char* k) {
      if (prefix.rfind("ilc20.", 0) == 0) ilc20.push_back(prefix + k);
    }
    std::string prefix;
    std::vector<std::string> groups, ilc20;
  } keys;
  o.Visit(keys);
  EXPECT_EQ(std::count(keys.groups.begin(), keys.groups.end(), "ilc20"), 1);
  EXPECT_EQ(keys.ilc20,
            (std::vector<std::string>{
                "ilc20.wifi_max_age_s", "ilc20.anchor", "ilc20.pdr.lowpass_cutoff_hz",
                "ilc20.pdr.step_min_peak_mps2", "ilc20.pdr.step_min_swing_mps2",
                "ilc20.pdr.step_min_interval_s", "ilc20.pdr.weinberg_k", "ilc20.pdr.gyro_weight"}));
  EXPECT_NO_THROW(o.Check());
  o.ilc20.pdr.gyro_weight = 1.5;
  try {
    o.Check();
    ADD_FAILURE();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.key(), "ilc20.pdr.gyro_weight");
  }
  o.ilc20.pdr.gyro_weight = 0.5;
  o.ilc20.anchor = "nowhere";
  try {
    o.Check();
    ADD_FAILURE();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.key(), "ilc20.anchor");
  }
  o.ilc20.anchor = "chain";
  o.read.ilc20.wifi_max_age_s = -1.0;
  EXPECT_THROW(o.Check(), OptionError);
  EXPECT_THROW(
      LoadConfigSectionFromString("parse:\n  ilc20:\n    pdr:\n      nope: 1\n", "test.yaml",
                                  "parse", [&](FieldVisitor& v) { o.Visit(v); }),
      InputError);
}

}  // namespace
}  // namespace rs
