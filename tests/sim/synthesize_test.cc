#include "pipeline/sim/synthesize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "pipeline/core/error.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/io/parse.h"
#include "pipeline/io/provenance.h"
#include "tests/io/test_util.h"
#include "tests/sim/sim_test_util.h"

namespace rs {
namespace {

constexpr double kT0 = 1.0e9;  // Epoch-like start time, as in real logs.

// `laps` laps of the square (2, 2)-(8, 2)-(8, 8)-(2, 8) at 0.5 m/s, 10 Hz, turning in place at
// the corners, plus a laser scan every 5 s.
Campaign SquareCampaign(int laps) {
  Campaign c;
  c.name = "square";
  c.robot_from_lidar = Se2(0.1, 0.0, 0.0);
  const Eigen::Vector2d corners[4] = {{2, 2}, {8, 2}, {8, 8}, {2, 8}};
  double t = kT0, theta = 0.0;
  Eigen::Vector2d p = corners[0];
  c.ground_truth.push_back({t, Se2(p.x(), p.y(), theta)});
  for (int lap = 0; lap < laps; ++lap) {
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d to = corners[(k + 1) % 4];
      const Eigen::Vector2d from = p;
      for (int i = 1; i <= 120; ++i) {  // 6 m in 12 s.
        p = from + (to - from) * (i / 120.0);
        t += 0.1;
        c.ground_truth.push_back({t, Se2(p.x(), p.y(), theta)});
      }
      for (int i = 1; i <= 10; ++i) {  // pi/2 in place in 1 s.
        t += 0.1;
        c.ground_truth.push_back({t, Se2(p.x(), p.y(), NormalizeAngle(theta + i * kPi / 20))});
      }
      theta = NormalizeAngle(theta + kPi / 2);
    }
  }
  for (double ts = kT0; ts <= t; ts += 5.0) {
    LaserScan s;
    s.t_s = ts;
    s.angle_min_rad = -kPi / 2;
    s.angle_increment_rad = kPi / 90;
    s.range_min_m = 0.1;
    s.range_max_m = 20.0;
    s.robot_from_sensor = c.robot_from_lidar;
    for (int b = 0; b < 91; ++b) {
      s.ranges_m.push_back(b % 7 == 0 ? 0.0f
                                      : static_cast<float>(1.0 + 0.037 * b + 1e-3 * (ts - kT0)));
    }
    c.scans.push_back(s);
  }
  return c;
}

World OneApWorld() {
  return LoadWorldFromString(MinimalWorldYaml("",
                                              "  noise_sigma_db: 0\n  shadowing_sigma_db: 0\n"
                                              "  miss_probability: 0\n  threshold_dbm: -150\n"),
                             "one-ap");
}

SynthesizeOptions OdometryOnly(int seed) {
  SynthesizeOptions o;
  o.seed = seed;
  o.radio = false;
  o.drift.left_scale = 1.01;
  o.drift.right_scale = 1.012;
  o.drift.wheel_noise_m_per_sqrt_m = 0.005;
  o.drift.heading_bias_rad_s = 0.001;
  return o;
}

double PositionError(const Trajectory& a, const Trajectory& b, size_t i) {
  return (a[i].world_from_robot.translation() - b[i].world_from_robot.translation()).norm();
}

TEST(SynthesizeTest, OdometryDriftGrowsWithDistanceAndIsSeeded) {
  const Campaign real = SquareCampaign(4);
  SynthesisSummary summary;
  const Campaign a = Synthesize(real, OdometryOnly(3), nullptr, &summary);
  ASSERT_EQ(a.odometry.size(), real.ground_truth.size());
  EXPECT_EQ(summary.synthesized, std::vector<std::string>{"odometry"});
  EXPECT_DOUBLE_EQ(a.odometry.front().t_s, kT0);
  const size_t n = a.odometry.size(), lap = (n - 1) / 4;
  const double after_one_lap = PositionError(a.odometry, real.ground_truth, lap);
  const double after_four_laps = PositionError(a.odometry, real.ground_truth, n - 1);
  EXPECT_GT(after_one_lap, 0.05);  // 1 % scale error and bias over 24 m.
  EXPECT_GT(after_four_laps, 2.0 * after_one_lap);
  // Same seed: identical; other seed: different.
  const Campaign again = Synthesize(real, OdometryOnly(3), nullptr);
  const Campaign other = Synthesize(real, OdometryOnly(4), nullptr);
  EXPECT_EQ(PositionError(a.odometry, again.odometry, n - 1), 0.0);
  EXPECT_GT(PositionError(a.odometry, other.odometry, n - 1), 1e-4);
}

TEST(SynthesizeTest, ZeroDriftReproducesGroundTruth) {
  const Campaign real = SquareCampaign(2);
  SynthesizeOptions o;
  o.radio = false;
  o.drift = OdometryParams();  // Scales 1, no bias, no noise:
  o.drift.wheel_noise_m_per_sqrt_m = 0.0;
  const Campaign out = Synthesize(real, o, nullptr);
  ASSERT_EQ(out.odometry.size(), real.ground_truth.size());
  for (size_t i = 0; i < out.odometry.size(); ++i) {
    ASSERT_LT(PositionError(out.odometry, real.ground_truth, i), 1e-9) << i;
    ASSERT_NEAR(NormalizeAngle(out.odometry[i].world_from_robot.theta() -
                               real.ground_truth[i].world_from_robot.theta()),
                0.0, 1e-9);
  }
}

TEST(SynthesizeTest, RealScansAndGroundTruthAreKept) {
  const Campaign real = SquareCampaign(1);
  const World world = OneApWorld();
  const Campaign out = Synthesize(real, OdometryOnly(1), &world);
  ASSERT_EQ(out.scans.size(), real.scans.size());
  for (size_t i = 0; i < real.scans.size(); ++i) {
    EXPECT_EQ(out.scans[i].t_s, real.scans[i].t_s);
    EXPECT_EQ(out.scans[i].ranges_m, real.scans[i].ranges_m);  // Bit-identical floats.
  }
  ASSERT_EQ(out.ground_truth.size(), real.ground_truth.size());
  EXPECT_EQ(out.ground_truth.back().world_from_robot.x(),
            real.ground_truth.back().world_from_robot.x());
  EXPECT_EQ(out.robot_from_lidar.x(), real.robot_from_lidar.x());
}

TEST(SynthesizeTest, RadioScansAtThePeriodWithPathLoss) {
  const Campaign real = SquareCampaign(1);
  const World world = OneApWorld();  // AP 298 at (1, 1): p0 -40 dBm, n 2.5, period 2 s.
  SynthesizeOptions o;
  o.odometry = false;
  SynthesisSummary summary;
  const Campaign out = Synthesize(real, o, &world, &summary);
  EXPECT_TRUE(out.odometry.empty());  // Nothing real to keep, none synthesized.
  EXPECT_EQ(summary.synthesized, std::vector<std::string>{"wifi"});
  const double duration_s = real.ground_truth.back().t_s - kT0;  // 52 s.
  ASSERT_NEAR(static_cast<double>(out.radio.size()), duration_s / 2.0, 1.5);
  EXPECT_EQ(summary.num_wifi_scans, out.radio.size());
  for (size_t k = 0; k < out.radio.size(); ++k) {
    const RadioScan& s = out.radio[k];
    ASSERT_EQ(s.readings.size(), 1u);
    EXPECT_EQ(s.readings[0].transmitter_id, WifiBssid(298));
    EXPECT_GE(s.t_s, kT0);
    if (k > 0) {
      EXPECT_NEAR(s.t_s - out.radio[k - 1].t_s, 2.0, 0.61);  // Jitter +-0.3 s.
    }
    const Eigen::Vector2d p = InterpolateAt(real.ground_truth, s.t_s)->translation();
    const double d_m = (p - Eigen::Vector2d(1, 1)).norm();
    EXPECT_NEAR(s.readings[0].rss_dbm, -40.0 - 25.0 * std::log10(d_m), 0.051) << d_m;
  }
}

TEST(SynthesizeTest, ResampleKeepsRealPosesAndInterpolatesShortGaps) {
  const Trajectory real = {{kT0, Se2(0, 0, 3.0)},
                           {kT0 + 1.0, Se2(1, 2, 3.0)},    // Straight.
                           {kT0 + 1.5, Se2(1, 3, -3.0)},   // Turns +0.283 rad through pi.
                           {kT0 + 10.0, Se2(5, 3, 0.0)},   // 8.5 s gap: not interpolated.
                           {kT0 + 10.5, Se2(8, 3, 0.0)}};  // 3 m step: not interpolated.
  const Trajectory out = ResampleTrajectory(real, 10.0, 5.0, 2.5);
  ASSERT_EQ(out.size(), 5u + 9u + 4u);
  ASSERT_TRUE(IsTimeSorted(out));
  EXPECT_EQ(out[0].t_s, kT0);
  EXPECT_EQ(out[10].t_s, kT0 + 1.0);
  EXPECT_EQ(out[15].t_s, kT0 + 1.5);
  EXPECT_EQ(out[16].t_s, kT0 + 10.0);
  // Times near 1e9 s carry ~1e-7 s of rounding.
  const Se2& mid = out[5].world_from_robot;
  EXPECT_NEAR(out[5].t_s - kT0, 0.5, 1e-6);
  EXPECT_NEAR(mid.x(), 0.5, 1e-6);
  EXPECT_NEAR(mid.y(), 1.0, 1e-6);
  EXPECT_NEAR(out[13].world_from_robot.theta(), NormalizeAngle(3.0 + 0.6 * (2 * kPi - 6.0)),
              1e-6);                  // t0 + 1.3 s.
  for (const StampedPose& p : out) {  // The truth InterpolateAt gives between real poses.
    if (p.t_s > kT0 + 1.5) break;
    const Se2 expected = *InterpolateAt(real, p.t_s);
    EXPECT_NEAR((p.world_from_robot.translation() - expected.translation()).norm(), 0.0, 1e-9);
    EXPECT_NEAR(NormalizeAngle(p.world_from_robot.theta() - expected.theta()), 0.0, 1e-9);
  }
  EXPECT_EQ(ResampleTrajectory(real, 0.0, 5.0, 2.0).size(), real.size());
  // A truth already on the grid gets nothing new.
  const Campaign square = SquareCampaign(1);
  EXPECT_EQ(ResampleTrajectory(square.ground_truth, 10.0, 5.0, 2.0).size(),
            square.ground_truth.size());
}

TEST(SynthesizeTest, RadioNeedsAWorldAndTruthIsRequired) {
  const Campaign real = SquareCampaign(1);
  EXPECT_THROW(Synthesize(real, SynthesizeOptions{}, nullptr), InputError);
  Campaign no_truth = real;
  no_truth.ground_truth.clear();
  EXPECT_THROW(Synthesize(no_truth, OdometryOnly(1), nullptr), InputError);
}

TEST(SynthesizeTest, ParsedCampaignRebuildsRanges) {
  const std::string dir = TestDir();
  Campaign real = SquareCampaign(1);
  real.odometry = real.ground_truth;
  WriteIntermediate(dir, real, MakeProvenance("test", "", "{}", {}));
  const Campaign back = ReadParsedCampaign(dir);
  EXPECT_EQ(back.name, "square");
  ASSERT_EQ(back.ground_truth.size(), real.ground_truth.size());
  ASSERT_EQ(back.scans.size(), real.scans.size());
  for (size_t i = 0; i < real.scans.size(); ++i) {
    ASSERT_EQ(back.scans[i].ranges_m.size(), real.scans[i].ranges_m.size());
    EXPECT_NEAR(back.scans[i].angle_increment_rad, real.scans[i].angle_increment_rad, 1e-9);
    for (size_t b = 0; b < real.scans[i].ranges_m.size(); ++b) {
      ASSERT_NEAR(back.scans[i].ranges_m[b], real.scans[i].ranges_m[b], 1e-4) << i << " " << b;
    }
  }
  EXPECT_NEAR(back.robot_from_lidar.x(), 0.1, 1e-9);
}

TEST(SynthesizeTest, CarmenIntelGetsOdometryAndRadio) {
  const std::string log =
      std::string(RS_SOURCE_DIR) + "/../shared/datasets/carmen-corrected/intel-corrected.log.gz";
  if (!std::filesystem::exists(log)) GTEST_SKIP() << "dataset not available: " << log;
  ParseOptions parse;
  parse.format = "carmen";
  const Campaign real = LoadCampaign(log, parse);
  ASSERT_GT(real.ground_truth.size(), 100u);
  const World world =
      LoadWorld(std::string(RS_SOURCE_DIR) + "/data/worlds/carmen-intel-radio.yaml");
  SynthesizeOptions o;
  o.drift = world.odometry;
  SynthesisSummary summary;
  const Campaign out = Synthesize(real, o, &world, &summary);
  EXPECT_EQ(out.scans.size(), real.scans.size());
  // One real pose per scan, 0.3-14 s and up to 1.2 m apart: resampled to 10 Hz, every real pose
  // kept.
  EXPECT_EQ(summary.num_ground_truth_real, real.ground_truth.size());
  EXPECT_EQ(out.ground_truth.size(),
            real.ground_truth.size() + summary.num_ground_truth_interpolated);
  EXPECT_GT(summary.num_ground_truth_interpolated, 20000u);
  for (size_t i = 0, j = 0; i < real.ground_truth.size(); ++i) {
    while (j < out.ground_truth.size() && out.ground_truth[j].t_s < real.ground_truth[i].t_s) ++j;
    ASSERT_LT(j, out.ground_truth.size());
    ASSERT_EQ(out.ground_truth[j].t_s, real.ground_truth[i].t_s);
    ASSERT_EQ(out.ground_truth[j].world_from_robot.x(), real.ground_truth[i].world_from_robot.x());
  }
  EXPECT_EQ(out.odometry.size(), out.ground_truth.size());
  // Every synthesized radio scan has a truth pose within 0.05 s (scored by rs-evaluate).
  size_t scored = 0;
  for (const RadioScan& s : out.radio) {
    const int k = NearestIndex(out.ground_truth, s.t_s);
    if (std::abs(out.ground_truth[k].t_s - s.t_s) <= 0.05) ++scored;
  }
  EXPECT_GT(scored, out.radio.size() * 99 / 100);
  const double duration_s = real.ground_truth.back().t_s - real.ground_truth.front().t_s;
  // Two WiFi phones (2.0 s, 2.5 s) and one LTE phone (1.5 s); the APs cover the lab.
  EXPECT_NEAR(static_cast<double>(summary.num_wifi_scans), duration_s / 2.0 + duration_s / 2.5,
              0.02 * duration_s);
  EXPECT_NEAR(static_cast<double>(summary.num_lte_scans), duration_s / 1.5, 0.02 * duration_s);
  EXPECT_EQ(out.radio.size(), summary.num_wifi_scans + summary.num_lte_scans);
  const std::vector<std::string> expected = {"odometry", "wifi", "lte"};
  EXPECT_EQ(summary.synthesized, expected);
}

}  // namespace
}  // namespace rs
