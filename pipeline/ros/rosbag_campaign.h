// Campaigns from ROS bags, ROS 1 (.bag) and ROS 2 (rosbag2 directory, .db3, .mcap), with the
// topics of RosbagOptions:
//   odometry      nav_msgs/Odometry on odometry_topic, or the odom_frame -> base frame
//                 transforms of tf2_msgs/TFMessage on tf_topic (odometry_source);
//   LiDAR         sensor_msgs/LaserScan or MultiEchoLaserScan (one echo per beam, multi_echo);
//   laser mount   the static transforms base frame -> scan frame_id on tf_static_topic, or
//                 robot_from_laser (laser_mount);
//   ground truth  nav_msgs/Odometry on ground_truth_topic (optional).
// Radio scans come from CSV logs beside the bag (radio_csv). This header includes no ROS
// header; the ROS 1 reader is built only with the ROS 1 libraries (RS_HAVE_ROS1).
#pragma once

#include <string>

#include "pipeline/io/campaign.h"
#include "pipeline/io/parse.h"
#include "pipeline/ros/bag_reader.h"

namespace rs {

// Reads the bag's messages; messages whose time does not increase on their topic are
// skipped and counted ("rosbag.out_of_order:<topic>"). A bag that cannot be opened, a
// message of the wrong type or a configured topic the bag lacks throws InputError(path, 0,
// ...); the last lists the bag's topics and types.
Campaign ReadRosbag(const std::string& path, const RosbagOptions& options,
                    ParseCounts* counts = nullptr);

// The same from an open bag (tests, converters).
Campaign ReadBagCampaign(BagReader& bag, const std::string& path, const RosbagOptions& options,
                         ParseCounts* counts = nullptr);

// The parse stage for format rosbag: ReadRosbag, then FinishCampaign.
Campaign LoadRosbagCampaign(const std::string& input, const ParseOptions& options,
                            ParseCounts* counts = nullptr);

// Writes a campaign's odometry (/odom), ground truth (/ground_truth, when known) and LiDAR
// scans (/scan) as a ROS 2 bag directory, stamped with their times (header and record).
// storage "sqlite3" | "mcap"; compression for MCAP: "" | "zstd" | "lz4". Radio scans are
// not written (they stay in CSV logs beside the bag). For tests and format conversion.
void WriteCampaignRosbag2(const Campaign& campaign, const std::string& dir,
                          const std::string& storage, const std::string& compression = "");

}  // namespace rs
