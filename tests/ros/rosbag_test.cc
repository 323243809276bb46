// ROS 1 bags written with Debian's librosbag_storage (only when rs_ros has ROS 1).
#include <gtest/gtest.h>

#ifdef RS_HAVE_ROS1
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/MultiEchoLaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include "pipeline/ros/rosbag_campaign.h"

#include <cmath>

#include "pipeline/core/error.h"
#include "tests/io/test_util.h"

namespace rs {
namespace {

nav_msgs::Odometry Odom(double t_s, double x_m, double yaw_rad) {
  nav_msgs::Odometry o;
  o.header.stamp = ros::Time(t_s);
  o.header.frame_id = "odom";
  o.child_frame_id = "base_link";
  o.pose.pose.position.x = x_m;
  o.pose.pose.position.y = 0.5 * x_m;
  o.pose.pose.orientation.z = std::sin(yaw_rad / 2);
  o.pose.pose.orientation.w = std::cos(yaw_rad / 2);
  return o;
}

// A bag with 10 odometry messages (one repeated time), 3 scans and ground truth.
std::string WriteBag(const std::string& dir) {
  const std::string path = dir + "/run.bag";
  rosbag::Bag bag;
  bag.open(path, rosbag::bagmode::Write);
  for (int i = 0; i < 10; ++i) {
    const double t_s = 100.0 + 0.1 * i;
    bag.write("/odom", ros::Time(t_s), Odom(t_s, 0.2 * i, 0.05 * i));
    bag.write("/truth", ros::Time(t_s), Odom(t_s, 0.21 * i, 0.0));
    if (i % 4 == 1) {
      sensor_msgs::LaserScan s;
      s.header.stamp = ros::Time(t_s);
      s.header.frame_id = "laser";
      s.angle_min = -1.0f;
      s.angle_increment = 0.5f;
      s.range_min = 0.1f;
      s.range_max = 10.0f;
      s.ranges = {1.0f, 2.0f, 20.0f, 3.0f, 4.0f};
      bag.write("/scan", ros::Time(t_s), s);
    }
  }
  bag.write("/odom", ros::Time(101.0), Odom(100.9, 9.0, 0.0));  // Same header time: skipped.
  bag.write("/chatter", ros::Time(101.0), Odom(101.0, 9.0, 0.0));
  bag.close();
  return path;
}

TEST(Rosbag, WritesAndReadsBackWithRadioCsv) {
  const std::string dir = TestDir();
  const std::string path = WriteBag(dir);
  WriteText(dir + "/phone.csv",
            "timestamp,BSSID,SSID,level,frequency\n"
            "100350,aa:bb:cc:dd:ee:01,x,-50,2412\n"
            "100350,aa:bb:cc:dd:ee:02,x,-105,2412\n");
  ParseOptions o;
  o.format = "rosbag";
  o.rosbag.ground_truth_topic = "/truth";
  o.rosbag.base_frame = "base_link";
  o.rosbag.robot_from_laser = {0.3, 0.0, 0.0};
  o.radio_csv.wifi_files = {"phone.csv"};
  o.Check();
  ParseCounts counts;
  const Campaign c = LoadRosbagCampaign(path, o, &counts);
  EXPECT_EQ(c.name, "run");
  ASSERT_EQ(c.odometry.size(), 10u);
  EXPECT_NEAR(c.odometry[4].t_s, 100.4, 1e-6);
  EXPECT_NEAR(c.odometry[4].world_from_robot.x(), 0.8, 1e-9);
  EXPECT_NEAR(c.odometry[4].world_from_robot.y(), 0.4, 1e-9);
  EXPECT_NEAR(c.odometry[4].world_from_robot.theta(), 0.2, 1e-9);
  EXPECT_EQ(counts.at("rosbag.out_of_order:/odom"), 1);
  ASSERT_EQ(c.ground_truth.size(), 10u);
  EXPECT_NEAR(c.ground_truth[9].world_from_robot.x(), 1.89, 1e-9);
  ASSERT_EQ(c.scans.size(), 3u);
  EXPECT_FLOAT_EQ(c.scans[1].ranges_m[3], 3.0f);
  EXPECT_NEAR(c.scans[0].angle_min_rad, -1.0, 1e-7);
  EXPECT_NEAR(c.scans[0].robot_from_sensor.x(), 0.3, 1e-12);
  EXPECT_EQ(ToPoints(c.scans[0]).p_in_sensor.size(), 4u);  // 20 m > range_max.
  ASSERT_EQ(c.radio.size(), 1u);
  EXPECT_EQ(c.radio[0].readings.size(), 1u);  // -105 dBm < min_rss_dbm.
  EXPECT_NEAR(c.radio[0].t_s, 100.35, 1e-9);

  // With the bag's record times the last odometry message (header 100.9, recorded 101.0)
  // is in order.
  o.rosbag.time_source = "bag";
  const Campaign by_record = LoadRosbagCampaign(path, o);
  ASSERT_EQ(by_record.odometry.size(), 11u);
  EXPECT_NEAR(by_record.odometry.back().t_s, 101.0, 1e-9);
}

TEST(Rosbag, BadBagsAreInputErrors) {
  const std::string dir = TestDir();
  const std::string path = WriteBag(dir);
  RosbagOptions o;
  o.ground_truth_topic = "/scan";  // LaserScan messages where Odometry is expected.
  try {
    ReadRosbag(path, o);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected nav_msgs/Odometry"), std::string::npos)
        << e.what();
  }
  o = RosbagOptions();
  o.base_frame = "robot";
  EXPECT_THROW(ReadRosbag(path, o), InputError);
  o = RosbagOptions();
  o.odometry_topic = "/nothing";
  EXPECT_THROW(ReadRosbag(path, o), InputError);
  WriteText(dir + "/junk.bag", "not a bag\n");
  EXPECT_THROW(ReadRosbag(dir + "/junk.bag", RosbagOptions()), InputError);
  EXPECT_THROW(ReadRosbag(dir + "/missing.bag", RosbagOptions()), InputError);
}

geometry_msgs::TransformStamped Transform(double t_s, const std::string& parent,
                                          const std::string& child, double x_m, double yaw_rad) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time(t_s);
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = x_m;
  t.transform.rotation.z = std::sin(yaw_rad / 2);
  t.transform.rotation.w = std::cos(yaw_rad / 2);
  return t;
}

// As a recorded robot bag: odometry only in /tf, the laser mount in /tf_static, a
// MultiEchoLaserScan, and an IMU-like topic the campaign does not use.
TEST(Rosbag, OdometryFromTfMountFromTfStaticMultiEcho) {
  const std::string dir = TestDir();
  const std::string path = dir + "/robot.bag";
  {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Write);
    tf2_msgs::TFMessage statics;
    statics.transforms.push_back(Transform(10.0, "base_link", "horizontal_laser", 0.15, 0.3));
    bag.write("/tf_static", ros::Time(10.0), statics);
    for (int i = 0; i < 12; ++i) {
      const double t_s = 10.0 + 0.1 * i;
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(Transform(t_s, "odom", "base_link", 0.1 * i, 0.02 * i));
      bag.write("/tf", ros::Time(t_s), tf);
      sensor_msgs::MultiEchoLaserScan s;
      s.header.stamp = ros::Time(t_s + 0.01);
      s.header.frame_id = "horizontal_laser";
      s.angle_min = -0.5f;
      s.angle_increment = 0.5f;
      s.range_min = 0.1f;
      s.range_max = 10.0f;
      s.ranges.resize(3);
      s.intensities.resize(3);
      s.ranges[0].echoes = {1.0f, 1.5f};
      s.intensities[0].echoes = {5.0f, 50.0f};
      s.ranges[2].echoes = {2.0f};
      s.intensities[2].echoes = {1.0f};
      bag.write("/horizontal_laser_2d", ros::Time(t_s + 0.01), s);
      bag.write("/chatter", ros::Time(t_s), Odom(t_s, 0.0, 0.0));
    }
    bag.close();
  }
  ParseOptions o;  // Only the format and the scan topic: nothing typed in by hand.
  o.format = "rosbag";
  o.rosbag.scan_topic = "/horizontal_laser_2d";
  o.Check();
  ParseCounts counts;
  Campaign c = LoadRosbagCampaign(path, o, &counts);
  EXPECT_EQ(counts.at("rosbag.odometry_source:tf"), 1);
  EXPECT_EQ(counts.at("rosbag.laser_mount:tf_static"), 1);
  ASSERT_EQ(c.odometry.size(), 12u);
  EXPECT_NEAR(c.odometry[5].world_from_robot.x(), 0.5, 1e-9);
  EXPECT_NEAR(c.odometry[5].world_from_robot.theta(), 0.1, 1e-9);
  EXPECT_NEAR(c.robot_from_lidar.x(), 0.15, 1e-9);
  EXPECT_NEAR(c.robot_from_lidar.theta(), 0.3, 1e-9);
  ASSERT_EQ(c.scans.size(), 12u);
  EXPECT_FLOAT_EQ(c.scans[0].ranges_m[0], 1.0f);
  EXPECT_TRUE(std::isnan(c.scans[0].ranges_m[1]));
  o.rosbag.multi_echo = "strongest";
  c = LoadRosbagCampaign(path, o);
  EXPECT_FLOAT_EQ(c.scans[0].ranges_m[0], 1.5f);
  EXPECT_FLOAT_EQ(c.scans[0].ranges_m[2], 2.0f);

  // A mistyped topic names the bag's topics and types.
  o.rosbag.scan_topic = "/scan";
  try {
    LoadRosbagCampaign(path, o);
    ADD_FAILURE();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scan topic '/scan' is not in the bag"), std::string::npos) << what;
    EXPECT_NE(what.find("/horizontal_laser_2d (sensor_msgs/MultiEchoLaserScan)"), std::string::npos)
        << what;
    EXPECT_NE(what.find("/tf (tf2_msgs/TFMessage)"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace rs

#endif  // RS_HAVE_ROS1
