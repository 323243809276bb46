// campaign_to_rosbag2: writes a campaign that rs-parse reads (native or CARMEN, per the parse
// section of a config) as a ROS 2 bag directory, to check that a bag gives the results of
// its source (docs/formats.md, "ROS bags"). Radio scans are not written: copy the radio CSV
// logs beside the bag and list them under radio_csv.
//   campaign_to_rosbag2 CAMPAIGN CONFIG OUT_DIR sqlite3|mcap [zstd|lz4]
#include <cstdio>
#include <exception>
#include <string>

#include "pipeline/core/error.h"
#include "pipeline/io/config.h"
#include "pipeline/ros/rosbag_campaign.h"

int main(int argc, char** argv) {
  if (argc < 5 || argc > 6) {
    std::fprintf(stderr, "usage: %s CAMPAIGN CONFIG OUT_DIR sqlite3|mcap [zstd|lz4]\n", argv[0]);
    return 2;
  }
  try {
    const auto options = rs::LoadOptions<rs::ParseOptions>(argv[2], "parse");
    const rs::Campaign c = rs::LoadCampaign(argv[1], options);
    rs::WriteCampaignRosbag2(c, argv[3], argv[4], argc == 6 ? argv[5] : "");
    std::fprintf(stderr, "campaign_to_rosbag2: %zu odometry, %zu ground truth, %zu scans -> %s\n",
                 c.odometry.size(), c.ground_truth.size(), c.scans.size(), argv[3]);
  } catch (const rs::InputError& e) {
    std::fprintf(stderr, "campaign_to_rosbag2: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "campaign_to_rosbag2: %s\n", e.what());
    return 1;
  }
  return 0;
}
