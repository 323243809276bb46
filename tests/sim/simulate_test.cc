#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "pipeline/core/trajectory.h"
#include "pipeline/sim/geometry.h"
#include "pipeline/sim/route.h"
#include "pipeline/sim/simulate.h"
#include "tests/io/test_util.h"
#include "tests/sim/sim_test_util.h"

namespace rs {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* kFiles[] = {"campaign.yaml", "odometry.csv",     "wifi.csv", "lte.csv",
                        "lidar.txt",     "ground_truth.csv", "walls.csv"};

TEST(SimulateTest, SameSeedSameBytesDifferentSeedDifferentData) {
  const World world = LoadWorld(WorldPath("small"));
  const std::string dir = TestDir();
  SimulateOptions options;
  options.seed = 4;
  WriteNativeCampaign(dir + "/a", Simulate(world, options));
  WriteNativeCampaign(dir + "/b", Simulate(world, options));
  options.seed = 5;
  WriteNativeCampaign(dir + "/c", Simulate(world, options));
  for (const char* f : kFiles) {
    const std::string a = ReadAll(dir + "/a/" + f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, ReadAll(dir + "/b/" + f)) << f;
  }
  for (const char* f : {"odometry.csv", "wifi.csv", "lte.csv", "lidar.txt"}) {
    EXPECT_NE(ReadAll(dir + "/a/" + f), ReadAll(dir + "/c/" + f)) << f;
  }
  // Ground truth and floor plan do not depend on the seed.
  EXPECT_EQ(ReadAll(dir + "/a/ground_truth.csv"), ReadAll(dir + "/c/ground_truth.csv"));
}

TEST(SimulateTest, OneAndThreeThreadsGiveTheSameBytes) {
  const World world = LoadWorld(WorldPath("small"));
  const std::string dir = TestDir();
  SimulateOptions options;
  options.seed = 6;
  options.lidar = false;
  WriteNativeCampaign(dir + "/t1", Simulate(world, options));
  options.threads = 3;  // More than the chunk's scans split evenly: uneven shares too.
  WriteNativeCampaign(dir + "/t3", Simulate(world, options));
  for (const char* f : {"wifi.csv", "lte.csv", "odometry.csv"}) {
    const std::string one = ReadAll(dir + "/t1/" + f);
    EXPECT_GT(one.size(), 1000u) << f;
    EXPECT_EQ(one, ReadAll(dir + "/t3/" + f)) << f;
  }
}

TEST(SimulateTest, CampaignRoundTripsAndStreamsAreIndependent) {
  const World world = LoadWorld(WorldPath("small"));
  SimulateOptions options;
  options.lidar = false;
  const Campaign c = Simulate(world, options);
  const std::string dir = TestDir();
  WriteNativeCampaign(dir, c);
  const Campaign r = ReadNativeCampaign(dir);
  ASSERT_EQ(r.radio.size(), c.radio.size());
  size_t wifi = 0, lte = 0, readings = 0;
  for (size_t k = 0; k < c.radio.size(); ++k) {
    ASSERT_NEAR(r.radio[k].t_s, c.radio[k].t_s, 1e-9);
    ASSERT_EQ(r.radio[k].device, c.radio[k].device);
    ASSERT_EQ(r.radio[k].readings.size(), c.radio[k].readings.size());
    for (size_t j = 0; j < c.radio[k].readings.size(); ++j) {
      EXPECT_EQ(r.radio[k].readings[j].transmitter_id, c.radio[k].readings[j].transmitter_id);
      EXPECT_NEAR(r.radio[k].readings[j].rss_dbm, c.radio[k].readings[j].rss_dbm, 1e-9);
      EXPECT_GE(c.radio[k].readings[j].rss_dbm, c.radio[k].technology == Technology::kWifi
                                                    ? world.wifi.threshold_dbm
                                                    : world.lte.threshold_dbm);
    }
    (c.radio[k].technology == Technology::kWifi ? wifi : lte)++;
    readings += c.radio[k].readings.size();
  }
  EXPECT_GT(wifi, 400u);  // Two phones every ~2.2 s for ~585 s.
  EXPECT_GT(lte, 600u);
  EXPECT_EQ(r.walls.size(), world.walls.size());
  EXPECT_EQ(r.odometry.size(), c.ground_truth.size());
  // Switching LiDAR off leaves the other streams untouched.
  options.lidar = true;
  const Campaign with_lidar = Simulate(world, options);
  EXPECT_FALSE(with_lidar.scans.empty());
  ASSERT_EQ(with_lidar.radio.size(), c.radio.size());
  EXPECT_EQ(with_lidar.radio.back().readings.back().rss_dbm,
            c.radio.back().readings.back().rss_dbm);
  EXPECT_EQ(with_lidar.odometry.back().world_from_robot.x(),
            c.odometry.back().world_from_robot.x());
}

// Smallest travelled distance between two visits of the same place (within 1.5 m).
double LongestLoop(const Trajectory& gt) {
  const std::vector<double> s = CumulativeDistance(gt);
  double best = 0.0;
  for (size_t i = 0; i < gt.size(); i += 20) {
    for (size_t j = i + 1; j < gt.size(); j += 5) {
      if (s[j] - s[i] > best &&
          (gt[i].world_from_robot.translation() - gt[j].world_from_robot.translation()).norm() <
              1.5) {
        best = s[j] - s[i];
      }
    }
  }
  return best;
}

TEST(SimulateTest, BundledRoutesMeetTheSpec) {
  const Trajectory building = sim::SimulateGroundTruth(LoadWorld(WorldPath("building")).route);
  EXPECT_GT(PathLength(building), 1000.0);
  EXPECT_GT(building.back().t_s - building.front().t_s, 30 * 60.0);
  EXPECT_GT(LongestLoop(building), 500.0);
  EXPECT_NEAR(building[1].t_s - building[0].t_s, 0.1, 1e-9);
  const Trajectory small = sim::SimulateGroundTruth(LoadWorld(WorldPath("small")).route);
  EXPECT_GT(PathLength(small), 150.0);
  EXPECT_LT(PathLength(small), 300.0);
  EXPECT_GT(LongestLoop(small), 100.0);
  // Constant speed 0.4 m/s when driving, never faster.
  for (size_t i = 1; i < small.size(); ++i) {
    const double v =
        (small[i].world_from_robot.translation() - small[i - 1].world_from_robot.translation())
            .norm() /
        (small[i].t_s - small[i - 1].t_s);
    ASSERT_LT(v, 0.4 + 1e-6);
  }
}

TEST(SimulateTest, BuildingRadioCoverage) {
  const World world = LoadWorld(WorldPath("building"));
  SimulateOptions options;
  options.lidar = false;
  const Campaign c = Simulate(world, options);
  size_t wifi_scans = 0, wifi_readings = 0, lte_scans = 0;
  for (const RadioScan& s : c.radio) {
    if (s.technology == Technology::kWifi) {
      ++wifi_scans;
      wifi_readings += s.readings.size();
    } else {
      ++lte_scans;
    }
  }
  const double per_scan = static_cast<double>(wifi_readings) / wifi_scans;
  EXPECT_GT(per_scan, 8.0);
  EXPECT_LT(per_scan, 30.0);
  EXPECT_GT(lte_scans, 5000u);

  // Revisits (same place, > 5 min apart) give similar WiFi fingerprints of one phone; places
  // 15-25 m apart do not: mean |dRSS| over common access points.
  std::vector<const RadioScan*> phone;
  for (const RadioScan& s : c.radio) {
    if (s.device == "phone-w1") phone.push_back(&s);
  }
  auto where = [&](const RadioScan* s) {
    return InterpolateAt(c.ground_truth, s->t_s)->translation();
  };
  auto mean_abs_diff = [](const RadioScan* a, const RadioScan* b) {
    double sum = 0.0;
    int n = 0;
    for (const RssReading& ra : a->readings) {
      for (const RssReading& rb : b->readings) {
        if (ra.transmitter_id == rb.transmitter_id) sum += std::abs(ra.rss_dbm - rb.rss_dbm), ++n;
      }
    }
    return n > 0 ? sum / n : -1.0;
  };
  double near_sum = 0, far_sum = 0;
  int near_n = 0, far_n = 0;
  for (size_t i = 0; i < phone.size(); i += 3) {
    for (size_t j = i + 1; j < phone.size(); j += 2) {
      const double d = (where(phone[i]) - where(phone[j])).norm();
      const double diff = mean_abs_diff(phone[i], phone[j]);
      if (diff < 0) continue;
      if (d < 1.0 && phone[j]->t_s - phone[i]->t_s > 300) near_sum += diff, ++near_n;
      if (d > 15 && d < 25) far_sum += diff, ++far_n;
    }
  }
  ASSERT_GT(near_n, 50);
  ASSERT_GT(far_n, 1000);
  EXPECT_LT(near_sum / near_n, 4.5);
  EXPECT_GT(far_sum / far_n, near_sum / near_n + 3.0);
}

TEST(SimulateTest, RobotAndLidarStayInFreeSpace) {
  for (const char* name : {"small", "building"}) {
    const World world = LoadWorld(WorldPath(name));
    const Trajectory gt = sim::SimulateGroundTruth(world.route);
    double min_robot = 1e9, min_sensor = 1e9;
    for (size_t i = 0; i < gt.size(); i += 2) {
      const Eigen::Vector2d robot = gt[i].world_from_robot.translation();
      const Eigen::Vector2d sensor =
          (gt[i].world_from_robot * world.lidar.robot_from_sensor).translation();
      for (const Wall& w : world.walls) {
        min_robot = std::min(min_robot, sim::PointSegmentDistance(robot, w.segment));
        min_sensor = std::min(min_sensor, sim::PointSegmentDistance(sensor, w.segment));
      }
    }
    EXPECT_GT(min_robot, 0.2) << name;
    EXPECT_GT(min_sensor, 0.1) << name;
  }
}

TEST(SimulateTest, SplitIntoSessionsRebasesEachSessionAndKeepsItsMotion) {
  Campaign c;
  for (int i = 0; i < 100; ++i) c.odometry.push_back({0.5 * i, Se2(0.3 * i, 0.1 * i, 0.02 * i)});
  const Campaign original = c;
  SplitIntoSessions(4, 50.0, 7, &c);
  ASSERT_EQ(c.odometry_segment_starts_s, (std::vector<double>{12.5, 25.0, 37.5}));
  EXPECT_EQ(c.session_names,
            (std::vector<std::string>{"session0", "session1", "session2", "session3"}));
  ASSERT_EQ(c.odometry.size(), original.odometry.size());
  for (size_t i = 1; i < c.odometry.size(); ++i) {
    const Se2 step = Between(c.odometry[i - 1].world_from_robot, c.odometry[i].world_from_robot);
    const Se2 truth =
        Between(original.odometry[i - 1].world_from_robot, original.odometry[i].world_from_robot);
    const bool session_start =
        c.odometry[i].t_s == 12.5 || c.odometry[i].t_s == 25.0 || c.odometry[i].t_s == 37.5;
    const double diff = (step.translation() - truth.translation()).norm();
    if (session_start) {
      EXPECT_GT(diff, 1.0) << "session start " << c.odometry[i].t_s << " not moved";
    } else {
      EXPECT_LT(diff, 1e-9) << i;  // Within a session the motion is unchanged.
      EXPECT_NEAR(step.theta(), truth.theta(), 1e-9);
    }
  }
  // Session 0 keeps its frame; the others start inside the spread; the same seed repeats.
  EXPECT_EQ(c.odometry[10].world_from_robot.x(), original.odometry[10].world_from_robot.x());
  EXPECT_LE(std::abs(c.odometry[25].world_from_robot.x()), 50.0);
  Campaign again = original;
  SplitIntoSessions(4, 50.0, 7, &again);
  EXPECT_EQ(again.odometry[60].world_from_robot.x(), c.odometry[60].world_from_robot.x());
  Campaign other = original;
  SplitIntoSessions(4, 50.0, 8, &other);
  EXPECT_NE(other.odometry[60].world_from_robot.x(), c.odometry[60].world_from_robot.x());
}

}  // namespace
}  // namespace rs
