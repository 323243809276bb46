#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "pipeline/io/atomic_file.h"
#include "pipeline/io/json_util.h"
#include "pipeline/radio/radio_map.h"
#include "pipeline/radio/radio_plots.h"
#include "synthetic_world.h"
#include "tests/io/test_util.h"

namespace rs::radio {
namespace {

TEST(RadioMap, PlacesFingerprintsAtInterpolatedPoses) {
  std::vector<RadioScan> scans(3);
  scans[0] = {1.0, Technology::kWifi, "p", {{"b", -50.0}, {"a", -60.0}}};
  scans[1] = {2.5, Technology::kWifi, "p", {{"a", -70.0}}};
  scans[2] = {30.0, Technology::kWifi, "p", {{"a", -70.0}}};  // Beyond the trajectory.
  const Trajectory traj = {{0.0, Se2(0, 0, 0)}, {4.0, Se2(8, 4, 0)}};
  FingerprintOptions o;
  o.merge_window_s = 0.0;
  const RadioMap map = BuildRadioMap(BuildFingerprints(scans, Technology::kWifi, o), traj);
  ASSERT_EQ(map.entries.size(), 2u);
  EXPECT_EQ(map.num_outside_trajectory, 1);
  EXPECT_NEAR(map.entries[0].world_from_robot.x(), 2.0, 1e-12);
  EXPECT_NEAR(map.entries[1].world_from_robot.y(), 2.5, 1e-12);
  EXPECT_EQ(RankTransmitters(map, 5), (std::vector<int>{0, 1}));  // "a" seen twice.

  const std::string dir = TestDir();
  WriteRadioMapCsv(dir + "/map.csv", map);
  EXPECT_EQ(ReadFileToString(dir + "/map.csv"),
            "t_s,x_m,y_m,technology,transmitter,rss_dbm\n"
            "1.000000,2.0000,1.0000,wifi,a,-60.00\n"
            "1.000000,2.0000,1.0000,wifi,b,-50.00\n"
            "2.500000,5.0000,2.5000,wifi,a,-70.00\n");
  WriteRadioMapJson(dir + "/map.json", map, Provenance());
  const Json doc = ReadJsonFile(dir + "/map.json");
  CheckSchema(doc, dir + "/map.json", "radioslam.radio_map", 1);
  ASSERT_EQ(doc["fingerprints"].size(), 2u);
  EXPECT_EQ(doc["fingerprints"][0]["rss_dbm"]["b"].get<double>(), -50.0);
}

// Two sessions: session 0 ends at 2 s at x = 2 m, session 1 starts at 10 s at x = 50 m. A
// fingerprint in the gap is never placed between the two (x = 26 m at 6 s would be a place
// nobody walked): near an end it is placed at that end, mid-gap it is left out.
TEST(RadioMap, NeverPlacesAFingerprintAcrossASessionGap) {
  std::vector<RadioScan> scans(4);
  scans[0] = {1.0, Technology::kWifi, "p", {{"a", -60.0}}};
  scans[1] = {3.5, Technology::kWifi, "p", {{"a", -61.0}}};  // 1.5 s after session 0's end.
  scans[2] = {6.0, Technology::kWifi, "p", {{"a", -62.0}}};  // 4 s from either end.
  scans[3] = {9.0, Technology::kWifi, "p", {{"a", -63.0}}};  // 1 s before session 1's start.
  const Trajectory traj = {
      {0.0, Se2()}, {2.0, Se2(2, 0, 0)}, {10.0, Se2(50, 0, 0)}, {12.0, Se2(52, 0, 0)}};
  FingerprintOptions o;
  o.merge_window_s = 0.0;
  const FingerprintSet set = BuildFingerprints(scans, Technology::kWifi, o);
  const RadioMap bridged = BuildRadioMap(set, traj);  // One session: the gap is walked.
  ASSERT_EQ(bridged.entries.size(), 4u);
  EXPECT_NEAR(bridged.entries[2].world_from_robot.x(), 26.0, 1e-9);
  const RadioMap map = BuildRadioMap(set, traj, {10.0}, RadioMapOptions().session_end_snap_s);
  ASSERT_EQ(map.entries.size(), 3u);
  EXPECT_EQ(map.num_outside_trajectory, 1);
  EXPECT_NEAR(map.entries[0].world_from_robot.x(), 1.0, 1e-12);
  EXPECT_EQ(map.entries[1].t_s, 3.5);  // The scan's own time, at session 0's end pose.
  EXPECT_EQ(map.entries[1].world_from_robot.x(), 2.0);
  EXPECT_EQ(map.entries[2].t_s, 9.0);
  EXPECT_EQ(map.entries[2].world_from_robot.x(), 50.0);
  const RadioMap strict = BuildRadioMap(set, traj, {10.0}, 1.0);
  ASSERT_EQ(strict.entries.size(), 2u);  // 1.5 s is beyond a 1 s tolerance; 1 s is not.
  EXPECT_EQ(strict.entries[1].world_from_robot.x(), 50.0);
}

TEST(RadioMap, WritesHeatmapsAndCoverage) {
  const SyntheticWorld w = MakeSyntheticWorld(1, 12, 2.0, 9);
  const FingerprintSet set = BuildFingerprints(w.scans, Technology::kWifi, FingerprintOptions());
  const RadioMap map = BuildRadioMap(set, w.ground_truth);
  RadioMapOptions o;
  o.num_heatmaps = 2;
  const std::string dir = TestDir() + "/plots";
  const auto files = SaveRadioMapPlots(dir, map, o);
  ASSERT_EQ(files.size(), 7u);  // 2 x (heatmap PNG, PGM, YAML) + coverage.
  for (const std::string& f : files) {
    EXPECT_TRUE(std::filesystem::exists(f)) << f;
    EXPECT_GT(std::filesystem::file_size(f), 100u) << f;
  }
  EXPECT_EQ(files.back(), dir + "/coverage_wifi.png");
  // The grid beside heatmap_0: a PGM whose size matches, a map_server YAML at cell_m.
  std::ifstream pgm(dir + "/heatmap_0_wifi.pgm", std::ios::binary);
  std::string magic;
  int cols = 0, rows = 0, max_value = 0;
  pgm >> magic >> cols >> rows >> max_value;
  pgm.get();
  const std::string pixels((std::istreambuf_iterator<char>(pgm)), std::istreambuf_iterator<char>());
  EXPECT_EQ(magic, "P5");
  EXPECT_EQ(max_value, 255);
  EXPECT_EQ(pixels.size(), static_cast<size_t>(rows) * cols);
  EXPECT_GT(std::count_if(pixels.begin(), pixels.end(), [](char c) { return c != 0; }), 0);
  std::ifstream yaml(dir + "/heatmap_0_wifi.yaml");
  const std::string text((std::istreambuf_iterator<char>(yaml)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("image: heatmap_0_wifi.pgm"), std::string::npos) << text;
  EXPECT_NE(text.find("mode: raw"), std::string::npos) << text;
  char resolution[64];
  std::snprintf(resolution, sizeof(resolution), "resolution: %.6f", o.cell_m);
  EXPECT_NE(text.find(resolution), std::string::npos) << text;
}

// The heatmap grid holds the Gaussian-kernel regression of the transmitter's dBm: two
// observations 4 m apart (-50 and -70 dBm), a cell between them read back from the PGM with
// the YAML's value range equals the kernel-weighted mean; cells beyond max_range_m hold no data.
TEST(RadioMap, HeatmapGridHoldsTheKernelRegression) {
  RadioMap map;
  map.transmitters.names = {"a"};
  map.entries = {{1.0, Se2(0, 0, 0), {0}, {-50.0}}, {2.0, Se2(4, 0, 0), {0}, {-70.0}}};
  RadioMapOptions o;
  o.num_heatmaps = 1;
  o.cell_m = 0.5;
  o.kernel_sigma_m = 2.0;
  o.max_range_m = 5.0;
  o.margin_m = 6.0;  // Grid [-6, 10] x [-6, 6]: 32 x 24 cells, corners beyond max_range_m.
  const std::string dir = TestDir() + "/grid";
  SaveRadioMapPlots(dir, map, o);
  std::ifstream pgm(dir + "/heatmap_0_wifi.pgm", std::ios::binary);
  std::string magic;
  int cols = 0, rows = 0, max_value = 0;
  pgm >> magic >> cols >> rows >> max_value;
  pgm.get();
  const std::string pixels((std::istreambuf_iterator<char>(pgm)), std::istreambuf_iterator<char>());
  ASSERT_EQ(cols, 32);
  ASSERT_EQ(rows, 24);
  ASSERT_EQ(pixels.size(), 32u * 24u);
  const std::string yaml = ReadFileToString(dir + "/heatmap_0_wifi.yaml");
  double lo = 0.0, hi = 0.0;
  ASSERT_EQ(std::sscanf(yaml.c_str() + yaml.find("value_min:"), "value_min: %lf", &lo), 1);
  ASSERT_EQ(std::sscanf(yaml.c_str() + yaml.find("value_max:"), "value_max: %lf", &hi), 1);
  EXPECT_NE(yaml.find("origin: [-6.000000, -6.000000, 0.000000]"), std::string::npos) << yaml;
  // The range: cells within max_range_m of one observation only hold its value.
  EXPECT_NEAR(lo, -70.0, 1e-3);
  EXPECT_NEAR(hi, -50.0, 1e-3);
  // Cell (col, row) from the bottom-left; PGM row 0 is the top.
  auto value = [&](int c, int r) {
    const int p = static_cast<unsigned char>(pixels[static_cast<size_t>(rows - 1 - r) * cols + c]);
    return p == 0 ? std::nan("") : lo + (p - 1) * (hi - lo) / 254.0;
  };
  const double quantum = (hi - lo) / 254.0;
  // Cell 15 / row 11: centre (1.75, -0.25), 1.77 m from the first, 2.26 m from the second.
  const double w0 = std::exp(-(1.75 * 1.75 + 0.0625) / 8.0);
  const double w1 = std::exp(-(2.25 * 2.25 + 0.0625) / 8.0);
  EXPECT_NEAR(value(15, 11), (-50.0 * w0 - 70.0 * w1) / (w0 + w1), quantum);
  // Symmetric about x = 2: cells 15 and 16 average to -60 dBm.
  EXPECT_NEAR(value(15, 11) + value(16, 11), -120.0, 2 * quantum);
  // At an observation the map leans to it.
  EXPECT_GT(value(12, 12), -55.0);  // Centre (0.25, 0.25), by the -50 dBm observation.
  EXPECT_LT(value(19, 12), -65.0);  // Centre (3.75, 0.25), by the -70 dBm observation.
  // A corner, more than 5 m from both: no data.
  EXPECT_TRUE(std::isnan(value(0, 0)));
  EXPECT_TRUE(std::isnan(value(31, 23)));
}

}  // namespace
}  // namespace rs::radio
