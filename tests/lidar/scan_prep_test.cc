#include "pipeline/lidar/scan_prep.h"

#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/io/config.h"
#include "pipeline/lidar/keyframes_io.h"
#include "pipeline/lidar/lidar_odometry.h"
#include "tests/io/test_util.h"
#include "tests/lidar/synthetic_scans.h"

namespace rs {
namespace {

ScanPoints LineScan() {
  // Beams 0..9 at ranges 0.05, 1, 2, ..., 9 m straight ahead (x axis), beam 5 isolated.
  ScanPoints s;
  s.range_min_m = 0.02;
  s.range_max_m = 20.0;
  s.num_beams = 10;
  s.robot_from_sensor = Se2(0.5, 0.0, kPi / 2);
  for (int k = 0; k < 10; ++k) {
    s.p_in_sensor.emplace_back(k == 0 ? 0.05f : 1.0f + 0.1f * k, 0.0f);
    s.beam.push_back(static_cast<uint16_t>(k));
  }
  s.p_in_sensor[5] = Eigen::Vector2f(5.0f, 3.0f);  // Spurious return far from its neighbours.
  return s;
}

TEST(ScanPrepTest, RangeLimitsBeamsIsolatedPointsAndMounting) {
  ScanPrepOptions o;
  o.voxel_m = 0.0;
  o.range_min_m = 0.1;
  o.range_max_m = 1.75;
  o.excluded_beams = {8, 9};
  o.isolated_point_m = 0.3;
  const PreparedScan p = PrepareScan(LineScan(), o);
  // Kept: beams 1..4, 6, 7 minus the isolated beam 5, and beams 8, 9 excluded; 0 too close.
  ASSERT_EQ(p.p_in_robot.size(), 6u);
  // Mounting: sensor x axis = robot y axis, offset 0.5 m in x.
  EXPECT_NEAR(p.p_in_robot[0].x(), 0.5, 1e-6);
  EXPECT_NEAR(p.p_in_robot[0].y(), 1.1, 1e-6);
  // Config override of the mounting.
  o.robot_from_sensor = {0.0, 0.0, 0.0};
  EXPECT_NEAR(PrepareScan(LineScan(), o).p_in_robot[0].x(), 1.1, 1e-6);
}

TEST(ScanPrepTest, VoxelGridIsDeterministicCentroids) {
  const std::vector<Eigen::Vector2d> pts = {{0.01, 0.01}, {0.09, 0.05}, {0.15, 0.0}, {0.02, 0.03}};
  const auto out = VoxelDownsample(pts, 0.1);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].x(), (0.01 + 0.09 + 0.02) / 3, 1e-12);
  EXPECT_NEAR(out[1].x(), 0.15, 1e-12);
  ScanPrepOptions o;
  o.max_points = 100;
  std::mt19937 rng(1);
  const auto scan = test::CastScan(test::Room(), Se2(3, 3, 0), Se2(), 0.01, &rng);
  EXPECT_EQ(PrepareScan(scan, o).p_in_robot.size(), 100u);
}

TEST(KeyframeTest, SelectsByDistanceRotationAndTime) {
  std::vector<double> t;
  std::vector<Se2> odom;
  for (int k = 0; k < 20; ++k) {  // 0.1 m per scan, then turning in place, then standing.
    t.push_back(k);
    odom.emplace_back(std::min(k, 10) * 0.1, 0.0, k > 10 && k <= 14 ? (k - 10) * 0.1 : 0.4);
  }
  odom[0] = Se2(0, 0, 0);
  for (int k = 1; k <= 10; ++k) odom[k] = Se2(k * 0.1, 0, 0);
  std::vector<bool> usable(20, true);
  usable[5] = false;
  KeyframeOptions o;
  o.min_translation_m = 0.35;
  o.min_rotation_rad = 0.25;
  o.max_interval_s = 0.0;
  std::vector<int> kf = SelectKeyframes(t, odom, usable, o);
  // Distance at 4 (0.4 m); 5 skipped, 8 (0.4 m after 4); rotation reaches 0.3 at 13.
  EXPECT_EQ(kf, (std::vector<int>{0, 4, 8, 13}));
  o.max_interval_s = 3.0;
  kf = SelectKeyframes(t, odom, usable, o);
  EXPECT_EQ(kf, (std::vector<int>{0, 3, 6, 9, 12, 15, 18}));
}

TEST(KeyframesIoTest, RoundTripAndErrors) {
  const std::string dir = TestDir();
  Provenance prov;
  prov.tool = "test";
  ScanPrepOptions prep;
  prep.voxel_m = 0.07;
  prep.range_max_m = 12.5;
  prep.excluded_beams = {0, 10};
  WriteKeyframesJson(dir + "/k.json", {{1.5, 3, 100}, {2.5, 7, 90}}, prep, prov);
  ScanPrepOptions back;
  const auto k = ReadKeyframesJson(dir + "/k.json", nullptr, &back);
  ASSERT_EQ(k.size(), 2u);
  EXPECT_EQ(k[1].scan_index, 7);
  EXPECT_DOUBLE_EQ(k[1].t_s, 2.5);
  EXPECT_DOUBLE_EQ(back.voxel_m, 0.07);
  EXPECT_DOUBLE_EQ(back.range_max_m, 12.5);
  EXPECT_EQ(back.excluded_beams, (std::vector<double>{0, 10}));
  EXPECT_EQ(back.min_points, prep.min_points);
  const std::string prep_json = R"("scan_prep": {"voxel_m": 0.1})";
  WriteText(dir + "/bad.json",
            R"({"schema": "radioslam.keyframes", "schema_version": 2, )" + prep_json + R"(,
                "keyframes": [{"t_s": 2, "scan_index": 1}, {"t_s": 1, "scan_index": 2}]})");
  EXPECT_THROW(ReadKeyframesJson(dir + "/bad.json"), InputError);
  // v1 (no scan_prep), an unknown scan_prep key, a bad value.
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    WriteText(dir + "/bad.json", text);
    try {
      ReadKeyframesJson(dir + "/bad.json", nullptr, &back);
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error(R"({"schema": "radioslam.keyframes", "schema_version": 1, "keyframes": []})",
               "re-run rs-lidar-odometry");
  expect_error(R"({"schema": "radioslam.keyframes", "schema_version": 2,
                   "scan_prep": {"voxel": 0.1}, "keyframes": []})",
               "voxel");
  expect_error(R"({"schema": "radioslam.keyframes", "schema_version": 2,
                   "scan_prep": {"voxel_m": -1}, "keyframes": []})",
               "voxel_m");
  std::vector<ScanPoints> scans(5);
  EXPECT_THROW(ReadKeyframesJson(dir + "/k.json", &scans), InputError);
}

TEST(LidarOptionsTest, YamlGroupsAndChecks) {
  LidarOdometryOptions o;
  LoadConfigSectionFromString(
      "lidar_odometry:\n  scan_prep:\n    voxel_m: 0.2\n  icp:\n    huber_m: 0.1\n", "cfg",
      "lidar_odometry", [&](FieldVisitor& v) { o.Visit(v); });
  EXPECT_DOUBLE_EQ(o.scan_prep.voxel_m, 0.2);
  EXPECT_DOUBLE_EQ(o.icp.huber_m, 0.1);
  EXPECT_NO_THROW(o.Check());
  o.icp.max_correspondence_m = -1;
  try {
    o.Check();
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.key(), "icp.max_correspondence_m");
  }
}

}  // namespace
}  // namespace rs
