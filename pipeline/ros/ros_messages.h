// The ROS messages the bag readers need, decoded from (and encoded to) their two wire formats:
//   kRos1: ROS1 serialization (roscpp_serialization): little-endian, no padding, strings as
//          uint32 length + bytes, variable arrays as uint32 count + elements, Header with seq.
//   kCdr:  ROS 2's CDR (OMG DDS-XTypes 1.3, 7.4.1 "XCDR1"), as rmw_fastrtps writes it: a
//          4-byte encapsulation header (00 01 = little endian, 00 00 = big endian), every
//          primitive aligned to its size counted from the byte after that header, strings as
//          uint32 length including the NUL + bytes + NUL, sequences as uint32 count +
//          elements, std_msgs/Header without seq and with int32 sec / uint32 nanosec.
// The message layouts follow the .msg definitions of sensor_msgs, nav_msgs, geometry_msgs and
// tf2_msgs. Truncated or inconsistent data throws WireError.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace rs {

enum class Wire { kRos1, kCdr };

class WireError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RosHeader {
  int64_t stamp_ns = 0;  // header.stamp in nanoseconds since the epoch.
  std::string frame_id;
  double stamp_s() const { return 1e-9 * static_cast<double>(stamp_ns); }
};

// geometry_msgs/Pose or Transform: translation and unit quaternion.
struct RosPose {
  double x = 0, y = 0, z = 0;
  double qx = 0, qy = 0, qz = 0, qw = 1;
  double yaw_rad() const;  // Heading about z.
};

struct RosOdometry {  // nav_msgs/Odometry (the covariances and twist are not kept).
  RosHeader header;
  std::string child_frame_id;
  RosPose pose;
};

// sensor_msgs/LaserScan and MultiEchoLaserScan share their geometry fields.
struct RosScanGeometry {
  float angle_min = 0, angle_max = 0, angle_increment = 0, time_increment = 0, scan_time = 0;
  float range_min = 0, range_max = 0;
};

struct RosLaserScan {
  RosHeader header;
  RosScanGeometry geometry;
  std::vector<float> ranges, intensities;
};

struct RosMultiEchoLaserScan {  // ranges[beam] = echoes of that beam (sensor_msgs/LaserEcho).
  RosHeader header;
  RosScanGeometry geometry;
  std::vector<std::vector<float>> ranges, intensities;
};

struct RosTransform {  // geometry_msgs/TransformStamped: parent header.frame_id -> child.
  RosHeader header;
  std::string child_frame_id;
  RosPose transform;
};

using RosTfMessage = std::vector<RosTransform>;  // tf2_msgs/TFMessage (also tf/tfMessage).

// "pkg/msg/Name" (ROS 2) and "pkg/Name" (ROS 1) name the same type: returns "pkg/Name".
std::string NormalizeRosType(const std::string& type);

RosOdometry DecodeOdometry(Wire wire, const uint8_t* data, size_t size);
RosLaserScan DecodeLaserScan(Wire wire, const uint8_t* data, size_t size);
RosMultiEchoLaserScan DecodeMultiEchoLaserScan(Wire wire, const uint8_t* data, size_t size);
RosTfMessage DecodeTfMessage(Wire wire, const uint8_t* data, size_t size);

// Encoders (little-endian CDR for kCdr), for writing test and converted bags.
std::vector<uint8_t> EncodeOdometry(Wire wire, const RosOdometry& m);
std::vector<uint8_t> EncodeLaserScan(Wire wire, const RosLaserScan& m);
std::vector<uint8_t> EncodeMultiEchoLaserScan(Wire wire, const RosMultiEchoLaserScan& m);
std::vector<uint8_t> EncodeTfMessage(Wire wire, const RosTfMessage& m);

}  // namespace rs
