#include "pipeline/map/occupancy.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "pipeline/io/formats.h"
#include "pipeline/map/rasterize.h"
#include "tests/io/test_util.h"
#include "tests/lidar/synthetic_scans.h"
#include "tests/map/square_room.h"

namespace rs {
namespace {

using test::RoomScans;
using test::SquareRoom;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(OccupancyTest, SquareRoomAtExactPosesIsFreeInsideUnknownOutside) {
  const OccupancyOptions o;
  const OccupancyGrid g = BuildOccupancyGrid(RoomScans(), o);
  // The room's centre is free, far outside is unknown (the walls: eval/map_quality_test.cc).
  int c = 0, r = 0;
  ASSERT_TRUE(g.CellOf(Eigen::Vector2d(3.0, 3.0), &c, &r));
  EXPECT_LT(g.Probability(c, r), o.free_thresh);
  ASSERT_TRUE(g.CellOf(Eigen::Vector2d(-0.8, -0.8), &c, &r));
  EXPECT_FALSE(g.observed[r * g.cols + c]);
}

TEST(OccupancyTest, MapServerPgmAndYamlConventions) {
  const std::string dir = TestDir();
  OccupancyOptions o;
  o.resolution_m = 0.5;
  o.margin_m = 0.0;
  OccupancyGrid g = MakeGrid(Eigen::Vector2d(-1.0, 2.0), Eigen::Vector2d(1.0, 3.0), o);
  ASSERT_EQ(g.cols, 4);
  ASSERT_EQ(g.rows, 2);
  // Bottom-left cell occupied, top-left free, the rest unknown.
  g.log_odds[0] = 2.0f;
  g.observed[0] = 1;
  g.log_odds[1 * g.cols + 0] = -2.0f;
  g.observed[1 * g.cols + 0] = 1;
  g.observed[1] = 1;  // Observed but undecided (p = 0.5): unknown.
  WriteMapServer(dir + "/map.pgm", dir + "/map.yaml", g, o);
  const std::string pgm = ReadAll(dir + "/map.pgm");
  const std::string header = "P5\n4 2\n255\n";
  ASSERT_EQ(pgm.size(), header.size() + 8);
  EXPECT_EQ(pgm.substr(0, header.size()), header);
  const auto* px = reinterpret_cast<const unsigned char*>(pgm.data() + header.size());
  // PGM row 0 = top = grid row 1.
  EXPECT_EQ(px[0], 254);  // top-left: free
  EXPECT_EQ(px[1], 205);
  EXPECT_EQ(px[4], 0);    // bottom-left: occupied
  EXPECT_EQ(px[5], 205);  // observed, undecided
  EXPECT_EQ(px[7], 205);  // never observed
  const std::string yaml = ReadAll(dir + "/map.yaml");
  EXPECT_NE(yaml.find("image: map.pgm\n"), std::string::npos);
  EXPECT_NE(yaml.find("resolution: 0.500000\n"), std::string::npos);
  EXPECT_NE(yaml.find("origin: [-1.000000, 2.000000, 0.000000]\n"), std::string::npos);
  EXPECT_NE(yaml.find("negate: 0\n"), std::string::npos);
  EXPECT_NE(yaml.find("occupied_thresh: 0.650000\n"), std::string::npos);
  EXPECT_NE(yaml.find("free_thresh: 0.196000\n"), std::string::npos);
  // The lower-left pixel's lower-left corner is the origin.
  int c = -1, r = -1;
  ASSERT_TRUE(g.CellOf(Eigen::Vector2d(-0.99, 2.01), &c, &r));
  EXPECT_EQ(c, 0);
  EXPECT_EQ(r, 0);
}

// Scans at 10..17 s; with the pose of 13 s gone and a session starting at 14 s, the scan of
// 13 s falls in a gap between two sessions: no pose is interpolated across it (it would be a
// made-up pose between two frames), so it is skipped; without sessions it is bridged.
TEST(RasterizeTest, NeverPosesAScanAcrossASessionGap) {
  test::RoomRun run;
  Trajectory gapped = run.truth;
  gapped.erase(gapped.begin() + 3);
  int skipped = -1;
  const auto bridged =
      PoseScans(run.scans, run.keyframes, gapped, ScanPrepOptions(), true, &skipped);
  EXPECT_EQ(bridged.size(), 8u);
  EXPECT_EQ(skipped, 0);
  const auto posed =
      PoseScans(run.scans, run.keyframes, gapped, ScanPrepOptions(), true, &skipped, {14.0});
  ASSERT_EQ(posed.size(), 7u);
  EXPECT_EQ(skipped, 1);
  const Se2 mount(0.1, 0.0, 0.0);  // The scans' own mounting (scan_prep sets none).
  const Se2 expected = run.truth[4].world_from_robot * mount;  // Session 1's first scan.
  EXPECT_NEAR(posed[3].world_from_sensor.x(), expected.x(), 1e-12);
  EXPECT_NEAR(posed[3].world_from_sensor.theta(), expected.theta(), 1e-12);
  const RasterizeResult r =
      RunRasterize(run.scans, run.keyframes, ScanPrepOptions(), gapped,
                   {{"odometry", gapped, {14.0}}, {"bridged", gapped}}, RasterizeOptions(), {14.0});
  EXPECT_EQ(r.maps[0].scans_skipped, 1);
  EXPECT_EQ(r.maps[1].scans_skipped, 1);
  EXPECT_EQ(r.maps[2].scans_skipped, 0);
}

TEST(RasterizeTest, WritesMapsCloudAndComparison) {
  const std::string dir = TestDir();
  test::RoomRun run;
  std::vector<ScanPoints>& scans = run.scans;
  std::vector<Keyframe>& keyframes = run.keyframes;
  Trajectory& truth = run.truth;
  Trajectory& shifted = run.shifted;
  truth.pop_back();  // The last scan lies outside this trajectory: skipped.
  RasterizeOptions o;
  const RasterizeResult r =
      RunRasterize(scans, keyframes, ScanPrepOptions(), truth, {{"drifted", shifted}}, o);
  ASSERT_EQ(r.maps.size(), 2u);
  EXPECT_EQ(r.maps[0].name, o.label);
  EXPECT_EQ(r.maps[0].scans_used, 7);
  EXPECT_EQ(r.maps[0].scans_skipped, 1);
  EXPECT_EQ(r.maps[1].name, "drifted");
  EXPECT_EQ(r.maps[1].scans_used, 8);
  // Comparison maps share one grid; the main map's own grid covers its scans only.
  EXPECT_EQ(r.maps[0].grid.cols, r.maps[1].grid.cols);
  EXPECT_EQ(r.maps[0].grid.origin_m, r.maps[1].grid.origin_m);
  EXPECT_LE(r.main_grid.cols * r.main_grid.rows, r.maps[0].grid.cols * r.maps[0].grid.rows);
  // A tighter range limit (the keyframes' scan_prep) integrates fewer points.
  ScanPrepOptions near;
  near.range_max_m = 2.0;
  const RasterizeResult short_range = RunRasterize(scans, keyframes, near, truth, {}, o);
  EXPECT_LT(short_range.cloud_in_world.size(), r.cloud_in_world.size());
  for (const Eigen::Vector2f& p : r.cloud_in_world) {
    ASSERT_TRUE(p.x() > -0.1 && p.x() < 6.1 && p.y() > -0.1 && p.y() < 6.1) << p.transpose();
  }
  WriteRasterizeOutputs(dir, r, o.grid);
  for (const char* f : {"map.pgm", "map.yaml", "map.png", "map_cloud.ply", "map_compare.png",
                        "map_compare_0.png", "map_compare_main.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  }
  // The merged cloud parses as PLY with one vertex per integrated point.
  size_t points = 0;
  for (size_t k = 0; k + 1 < scans.size(); ++k) points += scans[k].p_in_sensor.size();
  EXPECT_EQ(r.cloud_in_world.size(), points);
  const std::string ply = ReadAll(dir + "/map_cloud.ply");
  const size_t end = ply.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  EXPECT_NE(ply.find("element vertex " + std::to_string(points) + "\n"), std::string::npos);
  EXPECT_EQ(ply.size() - end - 11, points * 12);
  float x = 0, y = 0;
  std::memcpy(&x, ply.data() + end + 11, 4);
  std::memcpy(&y, ply.data() + end + 15, 4);
  EXPECT_FLOAT_EQ(x, r.cloud_in_world[0].x());
  EXPECT_FLOAT_EQ(y, r.cloud_in_world[0].y());
}

}  // namespace
}  // namespace rs
