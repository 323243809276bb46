#include "pipeline/io/campaign.h"

#include <gtest/gtest.h>

#include <cctype>

#include "pipeline/core/error.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"
#include "pipeline/io/parse.h"
#include "tests/io/test_util.h"

namespace rs {
namespace {

Campaign Tiny() {
  Campaign c;
  c.name = "tiny";
  c.robot_from_lidar = Se2(0.1, 0.0, 0.0);
  for (int i = 0; i < 20; ++i) {
    c.odometry.push_back({0.1 * i, Se2(0.04 * i, 0.0, 0.01 * i)});
    c.ground_truth.push_back({0.1 * i, Se2(0.04 * i, 0.001 * i, 0.0)});
  }
  c.radio.push_back({0.5,
                     Technology::kWifi,
                     "phone0",
                     {{"aa:00:00:00:00:01", -55.0}, {"aa:00:00:00:00:02", -99.0}}});
  c.radio.push_back({0.7, Technology::kLte, "phone1", {{LteCellId(1300, 17), -101.0}}});
  LaserScan s;
  s.t_s = 0.3;
  s.angle_min_rad = -1.0;
  s.angle_increment_rad = 0.5;
  s.range_min_m = 0.05;
  s.range_max_m = 20.0;
  s.ranges_m = {1.0f, 2.0f, 0.0f, 4.5f, 3.25f};
  s.robot_from_sensor = c.robot_from_lidar;
  c.scans.push_back(s);
  return c;
}

TEST(NativeCampaign, RoundTrip) {
  const std::string dir = TestDir();
  WriteNativeCampaign(dir, Tiny());
  const Campaign back = ReadNativeCampaign(dir);
  EXPECT_EQ(back.name, "tiny");
  ASSERT_EQ(back.odometry.size(), 20u);
  EXPECT_NEAR(back.odometry[7].world_from_robot.theta(), 0.07, 1e-6);
  ASSERT_EQ(back.radio.size(), 2u);
  EXPECT_EQ(back.radio[0].readings.size(), 2u);
  EXPECT_EQ(back.radio[1].readings[0].transmitter_id, "lte:1300:17");
  ASSERT_EQ(back.scans.size(), 1u);
  EXPECT_FLOAT_EQ(back.scans[0].ranges_m[4], 3.25f);
  EXPECT_NEAR(back.scans[0].robot_from_sensor.x(), 0.1, 1e-9);
}

TEST(NativeCampaign, ParseFiltersWeakReadings) {
  const std::string dir = TestDir();
  WriteNativeCampaign(dir, Tiny());
  ParseOptions options;
  options.min_rss_dbm = -90.0;
  const Campaign c = LoadCampaign(dir, options);
  EXPECT_EQ(c.radio[0].readings.size(), 1u);
}

TEST(NativeCampaign, SessionsRoundTrip) {
  const std::string dir = TestDir();
  Campaign c = Tiny();
  c.odometry_segment_starts_s = {c.odometry[5].t_s, c.odometry[12].t_s};
  c.session_names = {"morning", "noon", "evening"};
  WriteNativeCampaign(dir, c);
  const Campaign back = ReadNativeCampaign(dir);
  ASSERT_EQ(back.odometry_segment_starts_s.size(), 2u);
  EXPECT_EQ(back.odometry_segment_starts_s[0], back.odometry[5].t_s);
  EXPECT_EQ(back.odometry_segment_starts_s[1], back.odometry[12].t_s);
  EXPECT_EQ(back.session_names, c.session_names);
  // A campaign without sessions writes none and reads as one session.
  WriteNativeCampaign(dir, Tiny());
  EXPECT_TRUE(ReadNativeCampaign(dir).odometry_segment_starts_s.empty());
  EXPECT_TRUE(ReadNativeCampaign(dir).session_names.empty());
}

// Tiny() shifted by `t0_s`, its odometry in its own frame.
Campaign TinyAt(const std::string& name, double t0_s) {
  Campaign c = Tiny();
  c.name = name;
  for (StampedPose& p : c.odometry) p.t_s += t0_s;
  for (StampedPose& p : c.ground_truth) p.t_s += t0_s;
  for (RadioScan& s : c.radio) s.t_s += t0_s;
  for (LaserScan& s : c.scans) s.t_s += t0_s;
  return c;
}

TEST(MergeCampaigns, SessionsInStartOrderShiftedWhenOverlapping) {
  // b starts first; c overlaps a (both at 100 s): c is shifted after a.
  Campaign a = TinyAt("a", 100.0), b = TinyAt("b", 10.0), c = TinyAt("c", 100.0);
  c.odometry_segment_starts_s = {c.odometry[10].t_s};  // c has two sessions of its own.
  c.session_names = {"x", "y"};
  const Campaign m = MergeCampaigns({a, b, c}, {});
  EXPECT_EQ(m.name, "b+a+c");
  EXPECT_EQ(m.session_names, (std::vector<std::string>{"b", "a", "c/x", "c/y"}));
  ASSERT_EQ(m.odometry.size(), 60u);
  ASSERT_EQ(m.odometry_segment_starts_s.size(), 3u);
  for (size_t k = 1; k < m.odometry.size(); ++k)
    EXPECT_GT(m.odometry[k].t_s, m.odometry[k - 1].t_s);
  for (size_t k = 1; k < m.ground_truth.size(); ++k) {
    EXPECT_GT(m.ground_truth[k].t_s, m.ground_truth[k - 1].t_s);
  }
  for (size_t k = 1; k < m.radio.size(); ++k) EXPECT_GE(m.radio[k].t_s, m.radio[k - 1].t_s);
  for (size_t k = 1; k < m.scans.size(); ++k) EXPECT_GT(m.scans[k].t_s, m.scans[k - 1].t_s);
  // c starts 1 s after the end of a (its last record, 101.9 s): offset 2.9 s.
  ASSERT_EQ(m.session_time_offsets_s.size(), 4u);
  EXPECT_DOUBLE_EQ(m.session_time_offsets_s[0], 0.0);
  EXPECT_DOUBLE_EQ(m.session_time_offsets_s[1], 0.0);
  EXPECT_NEAR(m.session_time_offsets_s[2], 2.9, 1e-9);
  EXPECT_NEAR(m.session_time_offsets_s[3], 2.9, 1e-9);
  // Mapped back: recorded time = t_s - offset of the pose's session; nothing is lost.
  for (size_t k = 0; k < 20; ++k) {
    const StampedPose& p = m.odometry[40 + k];
    const int session = SessionOf(m.odometry_segment_starts_s, p.t_s);
    EXPECT_EQ(session, k < 10 ? 2 : 3);
    EXPECT_NEAR(p.t_s - m.session_time_offsets_s[session], c.odometry[k].t_s, 1e-9);
    EXPECT_EQ(p.world_from_robot.x(), c.odometry[k].world_from_robot.x());  // Frame kept.
  }
  EXPECT_EQ(m.radio.size(), 6u);
  EXPECT_EQ(m.scans.size(), 3u);
  EXPECT_EQ(m.odometry_segment_starts_s[0], m.odometry[20].t_s);
  // Names given replace the campaigns' names; equal names are made distinct.
  const Campaign named = MergeCampaigns({a, b}, {"run", "run"});
  EXPECT_EQ(named.session_names, (std::vector<std::string>{"run", "run-2"}));
  // One campaign is returned as is: no sessions invented.
  EXPECT_TRUE(MergeCampaigns({a}, {}).odometry_segment_starts_s.empty());
}

TEST(MergeCampaigns, DropsAndReportsRecordsOutsideTheirSessionsOdometry) {
  // b's phone and LiDAR start before its odometry (and record after it): merged after a, those
  // records would be interpolated between a's last pose and b's first.
  Campaign a = TinyAt("a", 10.0), b = TinyAt("b", 100.0);
  b.radio.insert(b.radio.begin(),
                 {99.5, Technology::kWifi, "phone0", {{"aa:00:00:00:00:01", -60.0}}});
  b.radio.push_back({102.5, Technology::kWifi, "phone0", {{"aa:00:00:00:00:01", -61.0}}});
  LaserScan early = b.scans[0];
  early.t_s = 99.8;
  b.scans.insert(b.scans.begin(), early);
  ParseCounts counts;
  const Campaign m = MergeCampaigns({a, b}, {}, 1.0, &counts);
  ASSERT_EQ(m.odometry_segment_starts_s.size(), 1u);
  EXPECT_EQ(m.radio.size(), 4u);  // Two of a, two of b: the early and the late one dropped.
  EXPECT_EQ(m.scans.size(), 2u);
  for (const RadioScan& s : m.radio) {
    EXPECT_FALSE(BetweenSessions(m.odometry, m.odometry_segment_starts_s, s.t_s)) << s.t_s;
    EXPECT_LE(s.t_s, m.odometry.back().t_s);
  }
  for (const LaserScan& s : m.scans) {
    EXPECT_FALSE(BetweenSessions(m.odometry, m.odometry_segment_starts_s, s.t_s)) << s.t_s;
  }
  EXPECT_EQ(counts["merge.radio_scans_outside_sessions"], 2);
  EXPECT_EQ(counts["merge.lidar_scans_outside_sessions"], 1);
  int warnings = 0;
  for (const auto& [key, n] : counts) {
    if (key.rfind(kWarningPrefix, 0) == 0) {
      ++warnings;
      EXPECT_NE(key.find("b: 2 radio and 1 LiDAR"), std::string::npos) << key;
    }
  }
  EXPECT_EQ(warnings, 1);
  // A campaign alone keeps its records (nothing to interpolate across).
  EXPECT_EQ(MergeCampaigns({b}, {}, 1.0, &counts).radio.size(), b.radio.size());
}

TEST(MergeCampaigns, RejectsDifferentLidarMounts) {
  Campaign a = TinyAt("a", 0.0), b = TinyAt("b", 10.0);
  b.robot_from_lidar = Se2(0.3, 0.0, 0.0);
  try {
    MergeCampaigns({a, b}, {});
    FAIL() << "merged different LiDAR mounts";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot_from_sensor"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("b"), std::string::npos) << e.what();
  }
}

TEST(CampaignSessionStats, LengthAndDurationStopAtSessions) {
  // Two sessions 1 km apart and 1000 s apart: 4 m and 2 m walked, 4 s and 2 s long.
  Campaign c;
  for (int i = 0; i <= 4; ++i) c.odometry.push_back({1.0 * i, Se2(1.0 * i, 0.0, 0.0)});
  for (int i = 0; i <= 2; ++i) c.odometry.push_back({1000.0 + i, Se2(1000.0, 1.0 * i, 0.0)});
  c.ground_truth = c.odometry;
  c.odometry_segment_starts_s = {1000.0};
  c.session_names = {"a", "b"};
  const std::vector<SessionStats> s = CampaignSessionStats(c);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].name, "a");
  EXPECT_EQ(s[1].num_odometry, 3);
  EXPECT_DOUBLE_EQ(s[0].duration_s, 4.0);
  EXPECT_DOUBLE_EQ(s[1].duration_s, 2.0);
  EXPECT_DOUBLE_EQ(s[0].odometry_length_m, 4.0);
  EXPECT_DOUBLE_EQ(s[1].ground_truth_length_m, 2.0);
  EXPECT_DOUBLE_EQ(s[1].t_start_s, 1000.0);
  // The summary sums them: 6 s and 6 m, not 1002 s and ~1006 m.
  const std::string dir = TestDir();
  WriteIntermediate(dir, c, MakeProvenance("rs-test", "", "{}", {}));
  const Json summary = ReadJsonFile(dir + "/campaign.json");
  EXPECT_DOUBLE_EQ(summary["duration_s"].get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(summary["odometry_length_m"].get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(summary["ground_truth_length_m"].get<double>(), 6.0);
  EXPECT_EQ(summary["sessions"].size(), 2u);
  EXPECT_EQ(summary["sessions"][1]["name"], "b");
  std::vector<double> starts;
  std::vector<std::string> names;
  ReadTrajectoryJson(dir + "/odometry.json", &starts, &names);
  EXPECT_EQ(starts, c.odometry_segment_starts_s);
  EXPECT_EQ(names, c.session_names);
}

// Each case corrupts one file and expects "file:line: message".
struct BadLine {
  const char* file;
  const char* content;
  int line;
  const char* message_part;
};

class RejectsBadInput : public ::testing::TestWithParam<BadLine> {};

TEST_P(RejectsBadInput, WithFileAndLine) {
  const std::string dir = TestDir();
  WriteNativeCampaign(dir, Tiny());
  WriteText(dir + "/" + GetParam().file, GetParam().content);
  try {
    ReadNativeCampaign(dir);
    FAIL() << "accepted bad " << GetParam().file;
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), GetParam().line) << e.what();
    EXPECT_NE(std::string(e.what()).find(GetParam().message_part), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(GetParam().file), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Parser, RejectsBadInput,
    ::testing::Values(
        BadLine{"odometry.csv", "t,x,y,theta\n", 1, "expected header"},
        BadLine{"odometry.csv", "t_s,x_m,y_m,theta_rad\n0,0,0,0\n1,0,zero,0\n", 3, "'y_m'"},
        BadLine{"odometry.csv", "t_s,x_m,y_m,theta_rad\n1,0,0,0\n0.5,0,0,0\n", 3,
                "does not increase"},
        BadLine{"odometry.csv", "t_s,x_m,y_m,theta_rad\n1,0,0\n", 2, "expected 4 fields"},
        BadLine{"wifi.csv",
                "t_s,device,bssid,ssid,rssi_dbm,freq_mhz\n1,p,aa,s,-40,2412\n1,p,,s,-40,2412\n", 3,
                "bssid"},
        BadLine{"wifi.csv", "t_s,device,bssid,ssid,rssi_dbm,freq_mhz\n1,p,aa,s,+40,2412\n", 2,
                "outside"},
        BadLine{"lte.csv", "t_s,device,earfcn,pci,rsrp_dbm\n1,p,1300,900,-90\n", 2, "pci"},
        BadLine{"lidar.txt", "# h\n1.0 -1 0.5 0.05 20 3 1 2\n", 2, "expected 3 ranges"},
        BadLine{"lidar.txt", "1.0 -1 0.5 0.05 20 2 1 -2\n", 1, "range 1"},
        BadLine{"lidar.txt", "1.0 -1 0.5 20 0.05 2 1 2\n", 1, "range limits"},
        BadLine{"campaign.yaml", "format: something\n", 1, "format"},
        BadLine{"campaign.yaml",
                "format: radioslam.campaign\nformat_version: 1\nsessions:\n  - {name: a}\n"
                "  - {name: b, start_s: 0.55}\n",
                5, "sessions[1].start_s: not the time of an odometry pose"},
        BadLine{"campaign.yaml",
                "format: radioslam.campaign\nformat_version: 1\nsessions:\n  - {name: a}\n"
                "  - {name: b}\n",
                5, "sessions[1].start_s: missing"},
        BadLine{"campaign.yaml",
                "format: radioslam.campaign\nformat_version: 1\nsessions:\n  - {name: a}\n"
                "  - {name: a, start_s: 0.5}\n",
                5, "sessions[1].name: 'a' given twice"},
        BadLine{"campaign.yaml",
                "format: radioslam.campaign\nformat_version: 1\nsessions:\n  - {name: a}\n"
                "  - {name: b, start_s: 0.8}\n  - {name: c, start_s: 0.5}\n",
                6, "sessions[2].start_s: not increasing"},
        BadLine{"campaign.yaml",
                "format: radioslam.campaign\nformat_version: 1\nsessions:\n  - {name: a, "
                "start_s: 0}\n",
                4, "sessions[0].start_s"}),
    [](const ::testing::TestParamInfo<BadLine>& info) {
      std::string name = std::to_string(info.index) + "_" + info.param.file;
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

}  // namespace
}  // namespace rs
