// ROS1 bags: nav_msgs/Odometry (odometry and optional ground truth) and
// sensor_msgs/LaserScan on topics from the config (RosbagOptions). Radio scans come from
// CSV logs beside the bag (radio_csv). Built only when RADIOSLAM_WITH_ROS is ON; this header
// includes no ROS header.
#pragma once

#include <string>

#include "pipeline/io/campaign.h"
#include "pipeline/io/parse.h"

namespace rs {

// Reads the bag's messages; messages whose time does not increase on their topic are
// skipped and counted ("rosbag.out_of_order:<topic>"). A bag that cannot be opened or a
// message of the wrong type throws InputError(path, 0, ...).
Campaign ReadRosbag(const std::string& path, const RosbagOptions& options,
                    ParseCounts* counts = nullptr);

// The parse stage for format rosbag: ReadRosbag, then FinishCampaign.
Campaign LoadRosbagCampaign(const std::string& input, const ParseOptions& options,
                            ParseCounts* counts = nullptr);

}  // namespace rs
