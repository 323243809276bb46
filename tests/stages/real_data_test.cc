// Radio SLAM on real smartphone traces (ILC 2.0 site 1, floor F1; ../shared): with PDR as
// odometry, WiFi SLAM must beat PDR. The pipeline.ilc20 ctest fixture runs `make pipeline`.
#include <gtest/gtest.h>

#include <filesystem>

#include "pipeline/io/json_util.h"

namespace rs {
namespace {

TEST(Ilc20, WifiSlamBeatsPedestrianDeadReckoning) {
  const std::string metrics = std::string(RS_BINARY_DIR) + "/regression/ilc20/eval/metrics.json";
  if (!std::filesystem::exists(metrics)) {
    GTEST_SKIP() << metrics << " is absent: ../shared/datasets/ilc20-site1-F1 is not there, or "
                 << "the pipeline.ilc20 fixture did not run";
  }
  const Json m = ReadJsonFile(metrics);
  const double pdr = m["trajectories"]["odometry"]["ate_m"]["rmse"].get<double>();
  const double wifi = m["trajectories"]["wifi"]["ate_m"]["rmse"].get<double>();
  RecordProperty("pdr_rmse_m", std::to_string(pdr));
  RecordProperty("wifi_rmse_m", std::to_string(wifi));
  // Measured 40.1 m against 60.0 m, with the 105 trace boundaries as weak odometry-gap edges
  // (50.2 m when they were ordinary PDR steps).
  EXPECT_LT(wifi, 0.75 * pdr);
  EXPECT_EQ(m["campaign"]["wifi"]["num_transmitters"].get<int>(), 2443);
}

}  // namespace
}  // namespace rs
