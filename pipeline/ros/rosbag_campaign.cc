#include "pipeline/ros/rosbag_campaign.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>

#include <cmath>
#include <filesystem>

#include "pipeline/core/error.h"

namespace rs {
namespace {

double Yaw(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

void Count(ParseCounts* counts, const std::string& key) {
  if (counts != nullptr) ++(*counts)["rosbag." + key];
}

}  // namespace

Campaign ReadRosbag(const std::string& path, const RosbagOptions& options, ParseCounts* counts) {
  Campaign c;
  c.name = std::filesystem::path(path).stem().string();
  c.robot_from_lidar =
      Se2(options.robot_from_laser[0], options.robot_from_laser[1], options.robot_from_laser[2]);
  std::vector<std::string> topics = {options.odometry_topic};
  if (!options.scan_topic.empty()) topics.push_back(options.scan_topic);
  if (!options.ground_truth_topic.empty()) topics.push_back(options.ground_truth_topic);
  try {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery(topics));
    for (const rosbag::MessageInstance& m : view) {
      const std::string& topic = m.getTopic();
      const bool is_odometry = topic == options.odometry_topic;
      const bool is_truth =
          topic == options.ground_truth_topic && !options.ground_truth_topic.empty();
      if (is_odometry || is_truth) {
        const nav_msgs::Odometry::ConstPtr odom = m.instantiate<nav_msgs::Odometry>();
        if (odom == nullptr) {
          throw InputError(
              path, 0,
              "topic '" + topic + "': expected nav_msgs/Odometry, found " + m.getDataType());
        }
        if (is_odometry && !options.base_frame.empty() &&
            odom->child_frame_id != options.base_frame) {
          throw InputError(path, 0,
                           "topic '" + topic + "': child_frame_id '" + odom->child_frame_id +
                               "', expected '" + options.base_frame + "'");
        }
        const double t_s =
            options.time_source == "header" ? odom->header.stamp.toSec() : m.getTime().toSec();
        const auto& p = odom->pose.pose;
        if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) ||
            !std::isfinite(Yaw(p.orientation))) {
          throw InputError(path, 0, "topic '" + topic + "': non-finite pose");
        }
        Trajectory& out = is_odometry ? c.odometry : c.ground_truth;
        if (!out.empty() && !(t_s > out.back().t_s)) {
          Count(counts, "out_of_order:" + topic);
          continue;
        }
        out.push_back({t_s, Se2(p.position.x, p.position.y, Yaw(p.orientation))});
        Count(counts, topic);
      } else {
        const sensor_msgs::LaserScan::ConstPtr scan = m.instantiate<sensor_msgs::LaserScan>();
        if (scan == nullptr) {
          throw InputError(
              path, 0,
              "topic '" + topic + "': expected sensor_msgs/LaserScan, found " + m.getDataType());
        }
        LaserScan s;
        s.t_s = options.time_source == "header" ? scan->header.stamp.toSec() : m.getTime().toSec();
        s.angle_min_rad = scan->angle_min;
        s.angle_increment_rad = scan->angle_increment;
        s.range_min_m = scan->range_min;
        s.range_max_m = scan->range_max;
        s.robot_from_sensor = c.robot_from_lidar;
        s.ranges_m = scan->ranges;
        if (!(s.angle_increment_rad != 0.0) || !(s.range_max_m > s.range_min_m)) {
          throw InputError(path, 0,
                           "topic '" + topic + "': bad geometry (angle_increment " +
                               std::to_string(s.angle_increment_rad) + ", range " +
                               std::to_string(s.range_min_m) + ".." +
                               std::to_string(s.range_max_m) + ")");
        }
        if (!c.scans.empty() && !(s.t_s > c.scans.back().t_s)) {
          Count(counts, "out_of_order:" + topic);
          continue;
        }
        c.scans.push_back(std::move(s));
        Count(counts, topic);
      }
    }
    bag.close();
  } catch (const rosbag::BagException& e) {
    throw InputError(path, 0, std::string("cannot read bag: ") + e.what());
  }
  if (c.odometry.empty()) {
    throw InputError(path, 0, "no nav_msgs/Odometry messages on '" + options.odometry_topic + "'");
  }
  return c;
}

Campaign LoadRosbagCampaign(const std::string& input, const ParseOptions& options,
                            ParseCounts* counts) {
  Campaign c = ReadRosbag(input, options.rosbag, counts);
  FinishCampaign(input, options, &c, counts);
  return c;
}

}  // namespace rs
