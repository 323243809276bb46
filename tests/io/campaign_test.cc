#include "pipeline/io/campaign.h"

#include <gtest/gtest.h>

#include <cctype>

#include "pipeline/core/error.h"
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
        BadLine{"campaign.yaml", "format: something\n", 1, "format"}),
    [](const ::testing::TestParamInfo<BadLine>& info) {
      std::string name = std::to_string(info.index) + "_" + info.param.file;
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

}  // namespace
}  // namespace rs
