#include <gtest/gtest.h>

#include "pipeline/core/error.h"
#include "pipeline/sim/world.h"
#include "tests/sim/sim_test_util.h"

namespace rs {
namespace {

// Expects LoadWorldFromString to throw an InputError at `line` whose message contains `part`.
void ExpectError(const std::string& yaml, int line, const std::string& part) {
  try {
    LoadWorldFromString(yaml, "w.yaml");
    FAIL() << "no error for:\n" << yaml;
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), "w.yaml");
  }
}

TEST(WorldTest, LoadsMinimalWorldWithDefaults) {
  const World w = LoadWorldFromString(MinimalWorldYaml(), "w.yaml");
  EXPECT_EQ(w.name, "t");
  EXPECT_EQ(w.walls.size(), 4u);
  EXPECT_DOUBLE_EQ(w.walls[0].attenuation_db, 5.0);
  ASSERT_EQ(w.aps.size(), 1u);
  EXPECT_DOUBLE_EQ(w.aps[0].p0_dbm, -40.0);
  EXPECT_DOUBLE_EQ(w.route.speed_m_s, 0.4);
  EXPECT_EQ(w.lidar.beams, 1081);
  EXPECT_DOUBLE_EQ(w.lidar.robot_from_sensor.x(), 0.2);
  EXPECT_TRUE(w.cells.empty());
}

TEST(WorldTest, BssidIsLowerCaseHex) {
  EXPECT_EQ(WifiBssid(298), "02:00:00:00:01:2a");
  EXPECT_EQ(WifiBssid(0), "02:00:00:00:00:00");
}

TEST(WorldTest, UnknownKeyReportsLine) {
  ExpectError(MinimalWorldYaml() + "colour: red\n", 11, "unknown key 'colour'");
  ExpectError(MinimalWorldYaml("", "  shadowing_sigma: 3\n"), 10,
              "unknown key 'wifi.shadowing_sigma'");
}

TEST(WorldTest, WrongTypeReportsKeyAndLine) {
  ExpectError(MinimalWorldYaml("", "  threshold_dbm: loud\n"), 10,
              "wifi.threshold_dbm: expected a number");
  ExpectError(MinimalWorldYaml("    - rect: [1, 2, 3]\n"), 5,
              "walls.items[1].rect: expected a list of 4");
  ExpectError(MinimalWorldYaml("", "  miss_probability: 1.5\n"), 10, "must be in [0, 1]");
}

TEST(WorldTest, RouteThroughWallIsRejected) {
  ExpectError(MinimalWorldYaml("    - segment: [10, 0, 10, 10]\n"), 7,
              "route.waypoints[0]: leg to the next waypoint passes 0.00 m from wall");
}

TEST(WorldTest, DoorsCutGaps) {
  const std::string yaml = MinimalWorldYaml(
      "    - segment: [10, 0, 10, 10]\n"
      "  doors: [[10, 5, 2]]\n");
  const World w = LoadWorldFromString(yaml, "w.yaml");
  // The partition is split into [0, 4] and [6, 10].
  ASSERT_EQ(w.walls.size(), 6u);
  EXPECT_NEAR(w.walls[4].segment.b.y(), 4.0, 1e-9);
  EXPECT_NEAR(w.walls[5].segment.a.y(), 6.0, 1e-9);
  ExpectError(MinimalWorldYaml("  doors: [[5, 5]]\n"), 5,
              "door at (5.00, 5.00) is not on any wall");
}

TEST(WorldTest, RoomsItemMakesPartitionsAndDoors) {
  const std::string yaml =
      "name: t\nwalls:\n  items:\n"
      "    - rooms: {rect: [0, 0, 12, 4], axis: x, count: 3, doors: north, door_width_m: 1}\n"
      "route: {waypoints: [[1, 6], [11, 6]]}\nwifi: {devices: [], aps: []}\n";
  const World w = LoadWorldFromString(yaml, "w.yaml");
  // 4 outer walls, 2 partitions; 3 doors split the north wall into 4 pieces (+3 walls).
  EXPECT_EQ(w.walls.size(), 9u);
  double north_length = 0.0;
  for (const Wall& wall : w.walls) {
    if (std::abs(wall.segment.a.y() - 4) < 1e-9 && std::abs(wall.segment.b.y() - 4) < 1e-9) {
      north_length += (wall.segment.b - wall.segment.a).norm();
    }
  }
  EXPECT_NEAR(north_length, 9.0, 1e-9);
}

TEST(WorldTest, UnknownPlaceAndLteBandWithoutCell) {
  ExpectError("name: t\nwalls: {items: [{rect: [0, 0, 5, 5]}]}\nroute: {waypoints: [A, [2, 2]]}\n",
              3, "unknown place 'A'");
  const std::string lte =
      MinimalWorldYaml() +
      "lte:\n  devices: [{name: l1, earfcn: 100}]\n  cells: [{pci: 1, position: [0, 500], "
      "earfcns: [200]}]\n";
  ExpectError(lte, 12, "scans EARFCN 100 but no cell transmits on it");
}

TEST(WorldTest, BundledWorldsLoad) {
  for (const char* name : {"small", "building"}) {
    const World w = LoadWorld(WorldPath(name));
    EXPECT_EQ(w.name, name);
    EXPECT_GT(w.walls.size(), 30u);
  }
  const World b = LoadWorld(WorldPath("building"));
  EXPECT_GE(b.aps.size(), 40u);
  EXPECT_LE(b.aps.size(), 60u);
  EXPECT_EQ(b.lte.devices.size(), 5u);
}

}  // namespace
}  // namespace rs
