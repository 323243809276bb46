// ICP odometry chain on a simulated ring-corridor run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/io/campaign.h"
#include "pipeline/io/config.h"
#include "pipeline/io/formats.h"
#include "pipeline/lidar/lidar_loops.h"
#include "pipeline/lidar/lidar_odometry.h"
#include "tests/io/test_util.h"
#include "tests/lidar/ring_run.h"

namespace rs {
namespace {

using test::SimRun;
using test::TheRun;
using test::TruthBetween;

TEST(LidarOdometryTest, ChainIsAccurateWithFewFallbacks) {
  const SimRun& r = TheRun();
  const LidarOdometryOptions options;
  const LidarOdometryResult result = RunLidarOdometry(r.scans, r.odometry, options);
  // 67 m at one keyframe per 3 scans (0.6 m; more at corners).
  EXPECT_GT(result.keyframes.size(), 105u);
  EXPECT_LT(result.keyframes.size(), 175u);
  const size_t num_chain = result.keyframes.size() - 1;
  ASSERT_EQ(result.constraints.size(), num_chain + result.num_skip);
  EXPECT_LE(result.num_fallback, static_cast<int>(num_chain / 20));
  std::vector<double> trans_err, odo_err;
  for (size_t k = 0; k < num_chain; ++k) {
    const Constraint& c = result.constraints[k];
    EXPECT_EQ(c.t_i_s, result.keyframes[k].t_s);
    EXPECT_EQ(c.t_j_s, result.keyframes[k + 1].t_s);
    const Se2 truth = TruthBetween(r, c.t_i_s, c.t_j_s);
    if (c.source == "icp") trans_err.push_back(Between(truth, c.i_from_j).translation().norm());
    odo_err.push_back(Between(truth, Between(*InterpolateAt(r.odometry, c.t_i_s),
                                             *InterpolateAt(r.odometry, c.t_j_s)))
                          .translation()
                          .norm());
  }
  std::sort(trans_err.begin(), trans_err.end());
  std::sort(odo_err.begin(), odo_err.end());
  EXPECT_LT(trans_err[trans_err.size() / 2], 0.01);
  EXPECT_LT(trans_err[trans_err.size() * 95 / 100], 0.03);
  EXPECT_LT(trans_err[trans_err.size() / 2], odo_err[odo_err.size() / 2]);
}

TEST(LidarOdometryTest, FallsBackToOdometryOnGarbageScan) {
  SimRun r = TheRun();
  std::vector<ScanPoints> scans(r.scans.begin(), r.scans.begin() + 40);
  // Scan 20 is replaced by returns of another place.
  std::mt19937 rng(1);
  scans[20] =
      test::CastScan(test::Room(), Se2(5, 3, 1), Se2(0.2, 0, 0), 0.01, &rng, 1081, scans[20].t_s);
  LidarOdometryOptions options;
  options.keyframes.min_translation_m = 0.15;  // Every scan is a keyframe.
  const LidarOdometryResult result = RunLidarOdometry(scans, r.odometry, options);
  ASSERT_EQ(result.keyframes.size(), 40u);
  // 19 -> 20 falls back; 21 is registered against the local map of keyframes 16..20, where
  // 16..19 are good.
  EXPECT_EQ(result.num_fallback, 1);
  EXPECT_EQ(result.constraints[19].source, "odometry-fallback");
  EXPECT_EQ(result.constraints[20].source, "icp");
  EXPECT_EQ(result.constraints[18].source, "icp");
  options.local_map_keyframes = 0;  // Keyframe to keyframe only: 20 -> 21 falls back too.
  EXPECT_EQ(RunLidarOdometry(scans, r.odometry, options).num_fallback, 2);
  // No skip edge reaches the garbage scan; the others bridge it.
  int bridging = 0;
  for (size_t k = 39; k < result.constraints.size(); ++k) {
    const Constraint& c = result.constraints[k];
    EXPECT_EQ(c.source, "icp-skip");
    EXPECT_NE(c.t_i_s, scans[20].t_s);
    EXPECT_NE(c.t_j_s, scans[20].t_s);
    if (c.t_i_s < scans[20].t_s && c.t_j_s > scans[20].t_s) ++bridging;
  }
  EXPECT_GE(bridging, 4);
  EXPECT_GT(result.num_skip_rejected, 0);
}

// Scans 0..39 of the ring run with scan 20 replaced by returns of another place, and a wheel
// slip there that turns the odometry by 0.05 rad: a fallback carries it into the chain.
struct SlipRun {
  std::vector<ScanPoints> scans;
  Trajectory odometry;
  SlipRun() {
    const SimRun& r = TheRun();
    scans.assign(r.scans.begin(), r.scans.begin() + 40);
    std::mt19937 rng(1);
    scans[20] =
        test::CastScan(test::Room(), Se2(5, 3, 1), Se2(0.2, 0, 0), 0.01, &rng, 1081, scans[20].t_s);
    odometry = r.odometry;
    const Se2 pivot = odometry[20].world_from_robot;
    for (size_t k = 21; k < odometry.size(); ++k) {
      odometry[k].world_from_robot =
          pivot * Se2(0.0, 0.0, 0.05) * Between(pivot, odometry[k].world_from_robot);
    }
  }
};

// Heading error of the chain (consecutive constraints composed) from keyframe a to b.
double ChainHeadingError(const LidarOdometryResult& result, size_t a, size_t b) {
  Se2 a_from_b;
  for (size_t k = a; k < b; ++k) a_from_b = a_from_b * result.constraints[k].i_from_j;
  const Se2 truth = TruthBetween(TheRun(), result.keyframes[a].t_s, result.keyframes[b].t_s);
  return std::abs(Between(truth, a_from_b).theta());
}

// The local map registers keyframe 21 against 16..20: the slip does not stay in the chain.
// Keyframe to keyframe, 20 -> 21 falls back and the chain keeps the slip.
TEST(LidarOdometryTest, LocalMapRemovesTheHeadingErrorOfAFallback) {
  const SlipRun slip;
  LidarOdometryOptions options;
  options.keyframes.min_translation_m = 0.15;  // Every scan is a keyframe.
  const LidarOdometryResult result = RunLidarOdometry(slip.scans, slip.odometry, options);
  ASSERT_EQ(result.keyframes.size(), 40u);
  EXPECT_EQ(result.constraints[20].source, "icp");
  EXPECT_LT(ChainHeadingError(result, 15, 25), 0.005);
  options.local_map_keyframes = 0;
  const LidarOdometryResult pairwise = RunLidarOdometry(slip.scans, slip.odometry, options);
  EXPECT_EQ(pairwise.constraints[20].source, "odometry-fallback");
  EXPECT_GT(ChainHeadingError(pairwise, 15, 25), 0.04);
}

// Keyframe to keyframe (no local map), skip edges bridging the fallbacks correct the slip (their
// bound is the fallback one); with the tight chain bound they would all be rejected.
TEST(LidarOdometryTest, SkipEdgesBridgeAFallbackThatTurnedTheChain) {
  const SlipRun slip;
  LidarOdometryOptions options;
  options.keyframes.min_translation_m = 0.15;  // Every scan is a keyframe.
  options.local_map_keyframes = 0;
  const double t_20 = slip.scans[20].t_s;
  auto bridging = [&](const LidarOdometryResult& result) {
    int count = 0;
    for (size_t k = 39; k < result.constraints.size(); ++k) {
      const Constraint& c = result.constraints[k];
      if (!(c.t_i_s < t_20 && c.t_j_s > t_20)) continue;
      ++count;
      const Se2 err = Between(TruthBetween(TheRun(), c.t_i_s, c.t_j_s), c.i_from_j);
      EXPECT_LT(std::abs(err.theta()), 0.005) << c.t_i_s << " " << c.t_j_s;
      EXPECT_LT(err.translation().norm(), 0.03) << c.t_i_s << " " << c.t_j_s;
    }
    return count;
  };
  const LidarOdometryResult result = RunLidarOdometry(slip.scans, slip.odometry, options);
  ASSERT_EQ(result.keyframes.size(), 40u);
  EXPECT_EQ(result.constraints[20].source, "odometry-fallback");
  EXPECT_GE(bridging(result), 4);
  options.skip_fallback_max_deviation_m = options.skip_max_deviation_m;
  options.skip_fallback_max_deviation_rad = options.skip_max_deviation_rad;
  EXPECT_EQ(bridging(RunLidarOdometry(slip.scans, slip.odometry, options)), 0);
}

double Attribute(const Constraint& c, const std::string& key) {
  for (const auto& [k, v] : c.attributes) {
    if (k == key) return v;
  }
  return -1.0;
}

// A skip edge measures the relative pose over h keyframes in one match, so its heading error
// is well below that of the h chain matches composed.
TEST(LidarOdometryTest, SkipEdgesBeatTheComposedChain) {
  const SimRun& r = TheRun();
  const LidarOdometryResult result = RunLidarOdometry(r.scans, r.odometry, LidarOdometryOptions());
  const size_t num_chain = result.keyframes.size() - 1;
  std::vector<Se2> chain(result.keyframes.size());
  for (size_t k = 0; k < num_chain; ++k) {
    chain[k + 1] = chain[k] * result.constraints[k].i_from_j;
  }
  auto index_of = [&](double t_s) {
    for (size_t k = 0; k < result.keyframes.size(); ++k) {
      if (result.keyframes[k].t_s == t_s) return k;
    }
    return result.keyframes.size();
  };
  std::vector<double> skip_err_rad, chain_err_rad;
  int counts[17] = {};
  for (size_t k = num_chain; k < result.constraints.size(); ++k) {
    const Constraint& c = result.constraints[k];
    ASSERT_EQ(c.source, "icp-skip");
    const int hop = static_cast<int>(Attribute(c, "hop"));
    ASSERT_TRUE(hop == 2 || hop == 4 || hop == 8 || hop == 16) << hop;
    ++counts[hop];
    const size_t i = index_of(c.t_i_s), j = index_of(c.t_j_s);
    ASSERT_EQ(j - i, static_cast<size_t>(hop));
    const Se2 truth = TruthBetween(r, c.t_i_s, c.t_j_s);
    const Se2 err = Between(truth, c.i_from_j);
    EXPECT_LT(err.translation().norm(), 0.05) << c.t_i_s << " " << c.t_j_s;
    if (hop != 4) continue;
    skip_err_rad.push_back(std::abs(err.theta()));
    chain_err_rad.push_back(std::abs(Between(truth, Between(chain[i], chain[j])).theta()));
  }
  std::printf("skip edges per hop: 2: %d, 4: %d, 8: %d, 16: %d of %zu keyframes\n", counts[2],
              counts[4], counts[8], counts[16], num_chain + 1);
  // The short hops almost always overlap on this narrow ring; the long ones around corners
  // mostly do not.
  EXPECT_GT(counts[2], static_cast<int>(num_chain * 9 / 10));
  EXPECT_GT(counts[4], static_cast<int>(num_chain * 7 / 10));
  std::sort(skip_err_rad.begin(), skip_err_rad.end());
  std::sort(chain_err_rad.begin(), chain_err_rad.end());
  const double skip_median = skip_err_rad[skip_err_rad.size() / 2];
  const double chain_median = chain_err_rad[chain_err_rad.size() / 2];
  std::printf("hop 4 heading error median: skip edge %.5f rad, composed chain %.5f rad\n",
              skip_median, chain_median);
  EXPECT_LT(skip_median, 0.85 * chain_median);
}

}  // namespace
}  // namespace rs

namespace rs {
namespace {

// Two sessions: the odometry of the second restarts at a far pose (as a merged campaign's
// would). No edge may cross the session start, and every attribute stays finite.
TEST(LidarOdometryTest, NoEdgeCrossesASessionStart) {
  const test::SimRun& r = test::TheRun();
  const double start_s = r.odometry[r.odometry.size() / 2].t_s;
  Trajectory odometry = r.odometry;
  const Se2 jump(40.0, -25.0, 2.4);
  const Se2 first_of_second = odometry[odometry.size() / 2].world_from_robot;
  for (size_t k = odometry.size() / 2; k < odometry.size(); ++k) {
    odometry[k].world_from_robot = jump * Between(first_of_second, odometry[k].world_from_robot);
  }
  const LidarOdometryOptions options;
  const LidarOdometryResult one = RunLidarOdometry(r.scans, r.odometry, options);
  const LidarOdometryResult two = RunLidarOdometry(r.scans, odometry, options, {start_s});
  EXPECT_EQ(two.num_session_starts, 1);
  EXPECT_EQ(one.num_session_starts, 0);
  int num_consecutive = 0;
  for (const Constraint& c : two.constraints) {
    EXPECT_EQ(c.t_i_s < start_s, c.t_j_s < start_s) << c.source << " " << c.t_i_s;
    for (const auto& [key, value] : c.attributes) EXPECT_TRUE(std::isfinite(value)) << key;
    num_consecutive += c.source != "icp-skip" ? 1 : 0;
  }
  EXPECT_EQ(num_consecutive, static_cast<int>(two.keyframes.size()) - 2);
  EXPECT_LE(two.num_fallback, one.num_fallback + 1);
}

// The fallback constraints' noise (std linear in the step) has its own key, not the pose
// graph's odometry_random_walk; the old shared key odometry_noise is rejected.
TEST(LidarOdometryOptions, FallbackOdometryNoiseHasItsOwnKey) {
  const std::string dir = TestDir();
  WriteText(dir + "/fallback.yaml",
            "lidar_odometry:\n  fallback_odometry_noise:\n    sigma_xy_base_m: 0.04\n");
  const auto o = LoadOptions<LidarOdometryOptions>(dir + "/fallback.yaml", "lidar_odometry");
  EXPECT_EQ(o.fallback_odometry_noise.sigma_xy_base_m, 0.04);
  // 2 m step: sigma_xy = 0.04 + 0.05 * 2.
  EXPECT_NEAR(OdometryInformation(Se2(2.0, 0.0, 0.0), o.fallback_odometry_noise)(0, 0),
              1.0 / (0.14 * 0.14), 1e-9);
  WriteText(dir + "/old.yaml", "lidar_odometry:\n  odometry_noise:\n    sigma_xy_base_m: 0.04\n");
  EXPECT_THROW(LoadOptions<LidarOdometryOptions>(dir + "/old.yaml", "lidar_odometry"), InputError);
}

}  // namespace
}  // namespace rs
