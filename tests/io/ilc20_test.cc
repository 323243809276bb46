#include "pipeline/io/ilc20.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "pipeline/core/error.h"
#include "pipeline/io/parse.h"
#include "tests/io/test_util.h"

namespace rs {
namespace {

const std::string kFloorDir = RS_SOURCE_DIR "/../shared/datasets/ilc20-site1-F1";

// A trace whose lines are out of time order, like the real files.
const char kTrace[] =
    "#\tstartTime:10000\n"
    "#\tSiteID:x\tFloorName:F1\n"
    "10010\tTYPE_WAYPOINT\t1.0\t2.0\n"
    "10020\tTYPE_ACCELEROMETER\t0.1\t0.2\t9.8\t3\n"
    "10020\tTYPE_GYROSCOPE\t0.0\t0.0\t0.1\t3\n"
    "10020\tTYPE_ROTATION_VECTOR\t0.0\t0.0\t0.0\t3\n"
    "10020\tTYPE_MAGNETIC_FIELD\t1\t2\t3\t3\n"
    "12000\tTYPE_WIFI\tnet\tAA:bb:cc:dd:ee:01\t-50\t2412\t11900\n"
    "12000\tTYPE_WIFI\tnet\taa:bb:cc:dd:ee:02\t-60\t5180\t8000\n"   // 4 s old: stale.
    "12000\tTYPE_WIFI\tnet\taa:bb:cc:dd:ee:01\t-45\t2412\t11950\n"  // Duplicate: stronger.
    "13000\tTYPE_WIFI\t\taa:bb:cc:dd:ee:03\t-70\t2437\t12999\n"
    "14010\tTYPE_WAYPOINT\t5.0\t2.0\n"
    "11010\tTYPE_WAYPOINT\t2.0\t2.0\n"
    "#\tendTime:14020\n";

TEST(Ilc20, ReadsSortsGroupsAndFilters) {
  const std::string path = TestDir() + "/trace1.txt";
  WriteText(path, kTrace);
  const Ilc20Trace t = ReadIlc20Trace(path, 9000, Ilc20Options());
  EXPECT_EQ(t.name, "trace1");
  EXPECT_EQ(t.start_ms, 10000);
  EXPECT_EQ(t.end_ms, 14020);
  ASSERT_EQ(t.waypoints.size(), 3u);
  EXPECT_DOUBLE_EQ(t.waypoints[1].t_s, 2.01);  // Sorted; seconds since the origin.
  ASSERT_EQ(t.wifi.size(), 2u);
  EXPECT_DOUBLE_EQ(t.wifi[0].t_s, 3.0);
  EXPECT_EQ(t.wifi[0].device, "trace1");
  ASSERT_EQ(t.wifi[0].readings.size(), 1u);
  EXPECT_EQ(t.wifi[0].readings[0].transmitter_id, "aa:bb:cc:dd:ee:01");
  EXPECT_DOUBLE_EQ(t.wifi[0].readings[0].rss_dbm, -45.0);
  EXPECT_EQ(t.counts.at("wifi_stale"), 1);
  EXPECT_EQ(t.counts.at("wifi_duplicate"), 1);
  EXPECT_EQ(t.counts.at("skipped:TYPE_MAGNETIC_FIELD"), 1);
  ASSERT_EQ(t.rotation.size(), 1u);
  EXPECT_DOUBLE_EQ(t.rotation[0].world_from_device.w(), 1.0);  // w from |(x, y, z)|.
  Eigen::Vector2d p;
  ASSERT_TRUE(WaypointPositionAt(t.waypoints, 3.51, &p));
  EXPECT_NEAR(p.x(), 3.5, 1e-9);
  EXPECT_FALSE(WaypointPositionAt(t.waypoints, 5.1, &p));

  Ilc20Options loose;
  loose.wifi_max_age_s = 10.0;
  EXPECT_EQ(ReadIlc20Trace(path, 9000, loose).wifi[0].readings.size(), 2u);
}

TEST(Ilc20, MalformedLinesNameFileAndLine) {
  const std::string dir = TestDir();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"x1\tTYPE_WAYPOINT\t1\t2", "timestamp"},
      {"10\tTYPE_WAYPOINT\t1", "expected 4"},
      {"10\tTYPE_WAYPOINT\t1\ty", "'y'"},
      {"10\tTYPE_WIFI\tn\tzz:bb:cc:dd:ee:01\t-50\t2412\t10", "MAC"},
      {"10\tTYPE_WIFI\tn\taa:bb:cc:dd:ee:01\t-500\t2412\t10", "outside"},
      {"10\tTYPE_WIFI\tn\taa:bb:cc:dd:ee:01\t-50\t2412", "expected 7"},
      {"10\tTYPE_ROTATION_VECTOR\t0.9\t0.9\t0.9\t3", "exceeds 1"},
      {"10\tTYPE_ACCELEROMETER\t1\t2\t3", "expected 6"},
      {"10\tWAYPOINT\t1\t2", "unknown record"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string path = dir + "/bad" + std::to_string(i) + ".txt";
    WriteText(path, "#\tstartTime:0\n" + cases[i].first + "\n");
    try {
      ReadIlc20Trace(path, 0, Ilc20Options());
      ADD_FAILURE() << "accepted: " << cases[i].first;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ":2: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(cases[i].second), std::string::npos) << e.what();
    }
  }
  WriteText(dir + "/nostart.txt", "10\tTYPE_WAYPOINT\t1\t2\n");
  EXPECT_THROW(ReadIlc20Trace(dir + "/nostart.txt", 0, Ilc20Options()), InputError);
}

TEST(Ilc20, OptionsAreChecked) {
  ParseOptions o;
  o.ilc20.wifi_max_age_s = -1.0;
  try {
    o.Check();
    ADD_FAILURE();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.key(), "ilc20.wifi_max_age_s");
  }
  o.ilc20.wifi_max_age_s = 0.0;
  EXPECT_NO_THROW(o.Check());
}

// Record counts measured on the shared floor (default options: 3 s WiFi age limit).
TEST(Ilc20, SharedFloorCounts) {
  if (!std::filesystem::exists(kFloorDir)) GTEST_SKIP() << "no shared dataset at " << kFloorDir;
  const std::vector<Ilc20Trace> traces = ReadIlc20Floor(kFloorDir, Ilc20Options());
  ASSERT_EQ(traces.size(), 106u);
  std::map<std::string, long long> total;
  size_t waypoints = 0, acc = 0, gyro = 0, rot = 0, readings = 0;
  for (size_t k = 0; k < traces.size(); ++k) {
    for (const auto& [key, n] : traces[k].counts) total[key] += n;
    waypoints += traces[k].waypoints.size();
    acc += traces[k].accelerometer.size();
    gyro += traces[k].gyroscope.size();
    rot += traces[k].rotation.size();
    for (const RadioScan& s : traces[k].wifi) readings += s.readings.size();
    if (k > 0) {
      EXPECT_GT(traces[k].start_ms, traces[k - 1].start_ms);
    }
  }
  EXPECT_EQ(total["TYPE_WIFI"], 601160);
  EXPECT_EQ(total["wifi_stale"], 306625);
  EXPECT_EQ(total["wifi_duplicate"], 248);
  EXPECT_EQ(total["wifi_scans"], 1689);
  EXPECT_EQ(readings, 294287u);
  EXPECT_EQ(waypoints, 742u);
  EXPECT_EQ(acc, 208328u);
  EXPECT_EQ(gyro, 208328u);
  EXPECT_EQ(rot, 208328u);
  EXPECT_DOUBLE_EQ(traces[0].waypoints[0].t_s, 0.263);  // Origin: first start, whole second.
}

}  // namespace
}  // namespace rs
