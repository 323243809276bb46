#include "pipeline/io/carmen.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>

#include "pipeline/core/error.h"
#include "pipeline/io/parse.h"
#include "tests/io/test_util.h"

namespace rs {
namespace {

const std::string kCarmenDir = RS_SOURCE_DIR "/../shared/datasets/carmen-corrected";

std::string FlaserLine(double t_s, double x_m) {
  std::string line = "FLASER 4 1.0 2.0 3.0 60.0 " + std::to_string(x_m) + " 0.5 0.1 " +
                     std::to_string(x_m) + " 0.5 0.1 " + std::to_string(t_s) + " host " +
                     std::to_string(t_s);
  return line;
}

const char kRobotLaser[] =
    "ROBOTLASER1 0 -1.5 3.0 1.0 20.0 0.01 0 4 1.0 2.0 25.0 4.0 0 "
    "1.2 2.0 0.0 1.0 2.0 0.0 0.0 0.0 0.5 0.5 0.0 7.5 host 7.5\n";

TEST(Carmen, PlainTextFlaserOdomAndRobotLaser) {
  const std::string path = TestDir() + "/log.txt";
  WriteText(path,
            "# comment\nPARAM robot_frontlaser_offset 0.2 nohost 0\n"
            "ODOM 0.0 0.0 0.0 0 0 0 1.0 host 1.0\n"
            "ODOM 0.1 0.0 0.0 0 0 0 2.0 host 2.0\n"
            "ODOM 0.1 0.0 0.0 0 0 0 0 host 0\n" +  // Out of order: skipped.
                FlaserLine(2.5, 1.0) +
                "\nNEFF 12\nSYNC x\n");
  CarmenOptions options;
  const CarmenLog log = ReadCarmenLog(path, options);
  ASSERT_EQ(log.odom.size(), 2u);
  EXPECT_EQ(log.counts.at("ODOM"), 2);
  EXPECT_EQ(log.counts.at("out_of_order:ODOM"), 1);
  EXPECT_EQ(log.counts.at("skipped:NEFF"), 1);
  EXPECT_EQ(log.counts.at("skipped:SYNC"), 1);
  ASSERT_EQ(log.scans.size(), 1u);
  const LaserScan& s = log.scans[0];
  EXPECT_DOUBLE_EQ(s.t_s, 2.5);
  EXPECT_NEAR(s.angle_min_rad, -kPi / 2, 1e-12);
  EXPECT_NEAR(s.angle_increment_rad, kPi / 4, 1e-12);  // 180 deg / 4 beams.
  EXPECT_NEAR(s.robot_from_sensor.x(), 0.2, 1e-12);    // From PARAM.
  EXPECT_EQ(ToPoints(s).p_in_sensor.size(), 3u);       // 60 m > range_max_m.
  // FLASER x y theta is the laser's pose; the robot is 0.2 m behind it.
  EXPECT_NEAR(log.laser_robot[0].world_from_robot.x(), 1.0 - 0.2 * std::cos(0.1), 1e-6);

  const std::string rl = TestDir() + "/robotlaser.log";
  WriteText(rl, kRobotLaser);
  const CarmenLog r = ReadCarmenLog(rl, options);
  ASSERT_EQ(r.scans.size(), 1u);
  EXPECT_DOUBLE_EQ(r.scans[0].angle_min_rad, -1.5);
  EXPECT_DOUBLE_EQ(r.scans[0].angle_increment_rad, 1.0);
  EXPECT_DOUBLE_EQ(r.scans[0].range_max_m, 20.0);
  EXPECT_NEAR(r.robot_from_laser.x(), 0.2, 1e-9);  // Laser at (1.2, 2), robot at (1, 2).
  EXPECT_NEAR(r.laser_robot[0].world_from_robot.y(), 2.0, 1e-12);
  EXPECT_EQ(ToPoints(r.scans[0]).p_in_sensor.size(), 3u);  // 25 m > max_range 20 m.
}

TEST(Carmen, GzipEqualsPlain) {
  const std::string dir = TestDir();
  const std::string text = "ODOM 0.5 0.25 0.1 0 0 0 1.0 host 1.0\n" + FlaserLine(1.5, 2.0) + "\n";
  WriteText(dir + "/a.log", text);
  gzFile gz = gzopen((dir + "/a.log.gz").c_str(), "wb");
  gzwrite(gz, text.data(), static_cast<unsigned>(text.size()));
  gzclose(gz);
  const CarmenLog plain = ReadCarmenLog(dir + "/a.log", CarmenOptions());
  const CarmenLog zipped = ReadCarmenLog(dir + "/a.log.gz", CarmenOptions());
  ASSERT_EQ(zipped.scans.size(), 1u);
  EXPECT_EQ(zipped.scans[0].ranges_m, plain.scans[0].ranges_m);
  EXPECT_DOUBLE_EQ(zipped.odom[0].world_from_robot.y(), 0.25);
}

TEST(Carmen, MalformedLinesNameFileAndLine) {
  const std::string dir = TestDir();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"ODOM 1 2 x 0 0 0 1.0 h 1.0", "theta"},
      {"ODOM 1 2 3 0 0", "at least 8 fields"},
      {"FLASER 3 1.0 2.0", "at least 12 fields"},
      {"FLASER -1 0 0 0 0 0 0 1 h 1", "'n'"},
      {"FLASER 2 1.0 -2.0 0 0 0 0 0 0 1 h 1", "negative"},
      {"FLASER 2 1.0 nan 0 0 0 0 0 0 1 h 1", "range"},
      {"ROBOTLASER1 0 -1.5 3.0 0.0 20 0.01 0 1 1.0 0 0 0 0 0 0 0 0 0 0 0 0 1 h 1",
       "must be positive"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string path = dir + "/bad" + std::to_string(i) + ".log";
    WriteText(path, "ODOM 0 0 0 0 0 0 0.5 h 0.5\n" + cases[i].first + "\n");
    try {
      ReadCarmenLog(path, CarmenOptions());
      ADD_FAILURE() << "accepted: " << cases[i].first;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 2) << e.what();
      EXPECT_NE(std::string(e.what()).find(path + ":2: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(cases[i].second), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ReadCarmenLog(dir + "/missing.log", CarmenOptions()), InputError);
}

TEST(Carmen, OptionsAreChecked) {
  ParseOptions o;
  o.format = "carmen";
  o.carmen.ground_truth = "gps";
  try {
    o.Check();
    ADD_FAILURE();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.key(), "carmen.ground_truth");
  }
  o.carmen.ground_truth = "laser";
  o.carmen.robot_from_laser = {1.0};
  EXPECT_THROW(o.Check(), OptionError);
}

// Record counts measured on the shared corrected logs.
TEST(Carmen, SharedCorrectedLogs) {
  if (!std::filesystem::exists(kCarmenDir)) GTEST_SKIP() << "no shared dataset at " << kCarmenDir;
  ParseOptions options;
  options.format = "carmen";
  ParseCounts counts;
  const Campaign intel = LoadCampaign(kCarmenDir + "/intel-corrected.log.gz", options, &counts);
  EXPECT_EQ(intel.name, "intel-corrected");
  EXPECT_EQ(intel.scans.size(), 906u);
  EXPECT_EQ(intel.ground_truth.size(), 906u);
  EXPECT_EQ(intel.odometry.size(), 9722u);
  EXPECT_EQ(counts.at("carmen.out_of_order:FLASER"), 4);
  EXPECT_EQ(counts.at("carmen.out_of_order:ODOM"), 4819);
  EXPECT_EQ(counts.at("carmen.skipped:NEFF"), 910);
  EXPECT_EQ(intel.scans[0].ranges_m.size(), 180u);
  // The canonical (float32, as a LaserScan holds it) geometry: pipeline/io/parse.h.
  EXPECT_EQ(intel.scans[0].angle_increment_rad, static_cast<double>(static_cast<float>(kPi / 180)));
  EXPECT_EQ(intel.scans[0].angle_min_rad, static_cast<double>(static_cast<float>(-kPi / 2)));
  EXPECT_NEAR(intel.ground_truth[0].t_s, 32.9068, 1e-9);
  EXPECT_NEAR(intel.ground_truth[0].world_from_robot.x(), 0.600266, 1e-9);
  EXPECT_NEAR(intel.ground_truth[0].world_from_robot.theta(), -0.354665, 1e-9);

  counts.clear();
  const Campaign aces = LoadCampaign(kCarmenDir + "/aces-corrected.log.gz", options, &counts);
  EXPECT_EQ(aces.scans.size(), 440u);
  EXPECT_EQ(aces.odometry.size(), 7374u);
  EXPECT_EQ(counts.at("carmen.out_of_order:ODOM"), 440);
  EXPECT_EQ(counts.count("carmen.out_of_order:FLASER"), 0u);
}

}  // namespace
}  // namespace rs

namespace rs {
namespace {

// A log of `n` FLASER messages (4 beams) with the given times, each after one ODOM record.
std::string ClockLog(const std::vector<std::string>& times) {
  std::string log;
  for (size_t i = 0; i < times.size(); ++i) {
    const std::string x = std::to_string(0.1 * i);
    log += "ODOM " + x + " 0 0 0 0 0 " + times[i] + " host 0\n";
    log += "FLASER 4 1.0 2.0 3.0 4.0 " + x + " 0 0 " + x + " 0 0 " + times[i] + " host 0\n";
  }
  return log;
}

TEST(CarmenClock, SequenceTimesByLineOrder) {
  const std::string path = TestDir() + "/seq.log";
  WriteText(path, ClockLog({"5", "5", "5", "5"}));
  CarmenOptions options;
  options.timestamps = "sequence";
  options.sequence_rate_hz = 2.0;
  const CarmenLog log = ReadCarmenLog(path, options);
  EXPECT_EQ(log.clock, "sequence");
  ASSERT_EQ(log.scans.size(), 4u);
  ASSERT_EQ(log.odom.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_DOUBLE_EQ(log.scans[k].t_s, (k + 1) / 2.0);
    EXPECT_DOUBLE_EQ(log.odom[k].t_s, (k + 0.5) / 2.0);  // Halfway before its laser message.
  }
}

TEST(CarmenClock, AutoFallsBackOnUselessClocksWithAWarning) {
  const std::string dir = TestDir();
  const std::vector<std::pair<std::string, std::vector<std::string>>> useless = {
      {"six_digits", {"1.23457e+09", "1.23457e+09", "1.23457e+09", "1.23457e+09", "1.23458e+09"}},
      {"zeros", {"0", "0", "0", "0"}},
      {"subnormal", {"4.9e-324", "1e-310", "2.2e-320", "3e-315"}},
      {"backwards", {"9", "8", "7", "6"}},
  };
  for (const auto& [name, times] : useless) {
    SCOPED_TRACE(name);
    WriteText(dir + "/" + name + ".log", ClockLog(times));
    CarmenOptions options;
    options.no_return_code_share = 0.0;  // 4.0 m, the largest range, repeats on 1/4 of beams.
    const CarmenLog log = ReadCarmenLog(dir + "/" + name + ".log", options);
    EXPECT_EQ(log.clock, "sequence");
    EXPECT_EQ(log.scans.size(), times.size());
    ASSERT_EQ(log.warnings.size(), 1u);
    EXPECT_NE(log.warnings[0].find("useless clock"), std::string::npos) << log.warnings[0];
  }
  // A good clock is kept, and `log` keeps even a useless one (then drops what does not
  // increase, and fails past max_dropped_share).
  WriteText(dir + "/good.log", ClockLog({"1.5", "2.0", "2.5", "3.0"}));
  CarmenOptions options;
  options.no_return_code_share = 0.0;
  const CarmenLog good = ReadCarmenLog(dir + "/good.log", options);
  EXPECT_EQ(good.clock, "log");
  EXPECT_TRUE(good.warnings.empty());
  EXPECT_DOUBLE_EQ(good.scans[2].t_s, 2.5);
  CarmenOptions log_clock;
  log_clock.timestamps = "log";
  try {
    ReadCarmenLog(dir + "/six_digits.log", log_clock);
    ADD_FAILURE() << "3 of 5 laser messages dropped must fail";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_dropped_share"), std::string::npos) << e.what();
  }
  log_clock.max_dropped_share = 0.9;
  EXPECT_EQ(ReadCarmenLog(dir + "/six_digits.log", log_clock).scans.size(), 2u);
  try {
    ReadCarmenLog(dir + "/subnormal.log", log_clock);
    ADD_FAILURE() << "subnormal times under the log clock must fail";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1) << e.what();
    EXPECT_NE(std::string(e.what()).find("subnormal"), std::string::npos) << e.what();
  }
}

TEST(CarmenClock, NoReturnCodeBecomesNoReturn) {
  const std::string path = TestDir() + "/code.log";
  std::string log;
  for (int i = 0; i < 10; ++i) {
    const std::string t = std::to_string(1.0 + i);
    // Beam 3 of each scan reads the code 32.76; real returns are shorter.
    log += "FLASER 4 1." + std::to_string(i) + " 2.5 3.0 32.76 0 0 0 0 0 0 " + t + " host 0\n";
  }
  WriteText(path, log);
  CarmenOptions options;
  const CarmenLog with = ReadCarmenLog(path, options);
  EXPECT_EQ(with.counts.at("no_return_code_beams"), 10);
  EXPECT_EQ(ToPoints(with.scans[0]).p_in_sensor.size(), 3u);
  options.no_return_code_share = 0.3;  // The code is on 25% of the beams: kept.
  const CarmenLog without = ReadCarmenLog(path, options);
  EXPECT_EQ(without.counts.count("no_return_code_beams"), 0u);
  EXPECT_EQ(ToPoints(without.scans[0]).p_in_sensor.size(), 4u);
}

TEST(CarmenClock, BeamSpacingCoversTheFieldOfView) {
  const std::string dir = TestDir();
  for (int n : {180, 181, 361}) {
    std::string line = "FLASER " + std::to_string(n);
    for (int k = 0; k < n; ++k) line += " 2." + std::to_string(k % 10);
    WriteText(dir + "/b.log", line + " 0 0 0 0 0 0 1.0 host 0\n");
    CarmenOptions options;
    const LaserScan s = ReadCarmenLog(dir + "/b.log", options).scans[0];
    const double last_deg = (s.angle_min_rad + (n - 1) * s.angle_increment_rad) * 180.0 / kPi;
    EXPECT_NEAR(last_deg, n == 180 ? 89.0 : 90.0, 1e-9) << n;  // auto: odd n is inclusive.
    options.flaser_beam_spacing = "exclusive";
    const LaserScan e = ReadCarmenLog(dir + "/b.log", options).scans[0];
    EXPECT_NEAR(e.angle_increment_rad, kPi / n, 1e-12);
    options.flaser_beam_spacing = "inclusive";
    options.flaser_fov_deg = 270.0;
    const LaserScan w = ReadCarmenLog(dir + "/b.log", options).scans[0];
    EXPECT_NEAR(w.angle_min_rad, -0.75 * kPi, 1e-12);
    EXPECT_NEAR(w.angle_increment_rad, 1.5 * kPi / (n - 1), 1e-12);
  }
}

}  // namespace
}  // namespace rs
