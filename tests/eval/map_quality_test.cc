#include "pipeline/eval/map_quality.h"

#include <gtest/gtest.h>

#include "pipeline/io/json_util.h"
#include "tests/io/test_util.h"
#include "tests/lidar/synthetic_scans.h"
#include "tests/map/square_room.h"

namespace rs {
namespace {

using test::RoomScans;
using test::SquareRoom;

TEST(MapQuality, SquareRoomAtExactPosesMatchesWalls) {
  const OccupancyOptions o;
  const OccupancyGrid g = BuildOccupancyGrid(RoomScans(), o);
  const MapQuality q = EvaluateMapQuality(g, SquareRoom(), o.occupied_thresh);
  EXPECT_GT(q.occupied_cells, 400);
  EXPECT_GE(q.occupied_near_wall_share, 0.90);
  EXPECT_GE(q.observed_wall_share, 0.95);
  EXPECT_NEAR(q.wall_length_m, 24.0, 1e-9);
  // A map from wrong poses (rotated by 5 deg about the centre) scores worse.
  auto wrong = RoomScans();
  for (auto& s : wrong)
    s.world_from_sensor = Se2(3, 3, 0.09) * Se2(-3, -3, 0) * s.world_from_sensor;
  const MapQuality bad = EvaluateMapQuality(BuildOccupancyGrid(wrong, o), SquareRoom(), 0.65);
  EXPECT_LT(bad.occupied_near_wall_share, 0.6);
}

// Every map of a rasterize run scored, the main map on its own grid; the JSON carries them.
TEST(MapQuality, ScoresEveryRasterizedMapAndWritesThem) {
  test::RoomRun run;
  std::vector<ScanPoints>& scans = run.scans;
  std::vector<Keyframe>& keyframes = run.keyframes;
  Trajectory& truth = run.truth;
  Trajectory& shifted = run.shifted;
  RasterizeOptions o;
  const RasterizeResult r =
      RunRasterize(scans, keyframes, ScanPrepOptions(), truth, {{"drifted", shifted}}, o);
  const std::vector<NamedMapQuality> q = EvaluateMaps(r, SquareRoom(), o);
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q[0].name, o.label);
  EXPECT_EQ(q[0].scans_used, 8);
  EXPECT_GE(q[0].quality.occupied_near_wall_share, 0.9);
  EXPECT_EQ(q[0].quality.occupied_cells,
            EvaluateMapQuality(r.main_grid, SquareRoom(), o.grid.occupied_thresh).occupied_cells);
  EXPECT_EQ(q[1].name, "drifted");
  EXPECT_LT(q[1].quality.occupied_near_wall_share, q[0].quality.occupied_near_wall_share);

  const std::string path = TestDir() + "/map_quality.json";
  Provenance prov;
  prov.tool = "test";
  WriteMapQualityJson(path, q, o, prov);
  const Json doc = ReadJsonFile(path);
  CheckSchema(doc, path, "radioslam.map_quality", 1);
  EXPECT_EQ(doc["tolerance_m"].get<double>(), o.wall_tolerance_m);
  ASSERT_EQ(doc["maps"].size(), 2u);
  EXPECT_EQ(doc["maps"][1]["name"], "drifted");
  EXPECT_EQ(doc["maps"][0]["occupied_cells"].get<int>(), q[0].quality.occupied_cells);
  EXPECT_DOUBLE_EQ(doc["maps"][1]["observed_wall_share"].get<double>(),
                   q[1].quality.observed_wall_share);
}

}  // namespace
}  // namespace rs
