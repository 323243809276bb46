#include "pipeline/ros/ros_messages.h"

#include <cmath>
#include <cstring>

namespace rs {
namespace {

// Reads one message. Each message layout is written once, as a Walk over an IO (WireIn
// or WireOut), so decoding and encoding cannot disagree.
class WireIn {
 public:
  WireIn(Wire wire, const uint8_t* data, size_t size) : wire_(wire), data_(data), size_(size) {
    if (wire_ != Wire::kCdr) return;
    if (size_ < 4 || data_[0] != 0 || (data_[1] != 0 && data_[1] != 1)) {
      throw WireError("not CDR: bad encapsulation header");
    }
    little_endian_ = data_[1] == 1;
    base_ = pos_ = 4;
  }
  Wire wire() const { return wire_; }

  template <typename T>
  void Prim(T& value) {
    Align(sizeof(T));
    Need(sizeof(T));
    uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, data_ + pos_, sizeof(T));
    if (!little_endian_) {
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    }
    std::memcpy(&value, bytes, sizeof(T));
    pos_ += sizeof(T);
  }
  void String(std::string& s) {
    uint32_t n = 0;
    Prim(n);
    Need(n);
    size_t len = n;
    if (wire_ == Wire::kCdr) {
      if (n == 0 || data_[pos_ + n - 1] != 0) throw WireError("CDR string without NUL");
      len = n - 1;
    }
    s.assign(reinterpret_cast<const char*>(data_ + pos_), len);
    pos_ += n;
  }
  // Element count of a sequence whose elements take at least min_bytes each.
  size_t Count(size_t /*current*/, size_t min_bytes) {
    uint32_t n = 0;
    Prim(n);
    if (static_cast<uint64_t>(n) * min_bytes > size_ - pos_) {
      throw WireError("sequence of " + std::to_string(n) + " elements overruns the message");
    }
    return n;
  }
  template <typename T>
  void Resize(std::vector<T>& v, size_t n) {
    v.resize(n);
  }
  void SkipDoubles(size_t n) {
    double d = 0;
    for (size_t i = 0; i < n; ++i) Prim(d);
  }

 private:
  void Align(size_t n) {
    if (wire_ == Wire::kCdr) pos_ = base_ + ((pos_ - base_ + n - 1) / n) * n;
  }
  void Need(size_t n) const {
    if (pos_ > size_ || n > size_ - pos_) throw WireError("message truncated");
  }
  Wire wire_;
  const uint8_t* data_;
  size_t size_;
  size_t base_ = 0, pos_ = 0;
  bool little_endian_ = true;
};

class WireOut {
 public:
  explicit WireOut(Wire wire) : wire_(wire) {
    if (wire_ == Wire::kCdr) bytes_ = {0x00, 0x01, 0x00, 0x00};  // CDR_LE, options 0.
    base_ = bytes_.size();
  }
  Wire wire() const { return wire_; }
  std::vector<uint8_t> Take() { return std::move(bytes_); }

  template <typename T>
  void Prim(T& value) {
    if (wire_ == Wire::kCdr) {
      while ((bytes_.size() - base_) % sizeof(T) != 0) bytes_.push_back(0);
    }
    const size_t at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &value, sizeof(T));  // Host order: little endian.
  }
  void String(std::string& s) {
    uint32_t n = static_cast<uint32_t>(s.size() + (wire_ == Wire::kCdr ? 1 : 0));
    Prim(n);
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    if (wire_ == Wire::kCdr) bytes_.push_back(0);
  }
  size_t Count(size_t current, size_t /*min_bytes*/) {
    uint32_t n = static_cast<uint32_t>(current);
    Prim(n);
    return current;
  }
  template <typename T>
  void Resize(std::vector<T>&, size_t) {}
  void SkipDoubles(size_t n) {
    double zero = 0;
    for (size_t i = 0; i < n; ++i) Prim(zero);
  }

 private:
  Wire wire_;
  std::vector<uint8_t> bytes_;
  size_t base_ = 0;
};

// std_msgs/Header: ROS1 {uint32 seq, time {uint32 sec, uint32 nsec}, string frame_id};
// ROS 2 {builtin_interfaces/Time {int32 sec, uint32 nanosec}, string frame_id}.
template <class IO>
void Walk(IO& io, RosHeader& h) {
  int64_t sec =
      h.stamp_ns >= 0 ? h.stamp_ns / 1000000000 : -((-h.stamp_ns + 999999999) / 1000000000);
  uint32_t nsec = static_cast<uint32_t>(h.stamp_ns - sec * 1000000000);
  if (io.wire() == Wire::kRos1) {
    uint32_t seq = 0, usec = static_cast<uint32_t>(sec);
    io.Prim(seq);
    io.Prim(usec);
    io.Prim(nsec);
    sec = usec;
  } else {
    int32_t isec = static_cast<int32_t>(sec);
    io.Prim(isec);
    io.Prim(nsec);
    sec = isec;
  }
  h.stamp_ns = sec * 1000000000 + nsec;
  io.String(h.frame_id);
}

// geometry_msgs/Pose {Point position, Quaternion orientation}; Transform {Vector3, Quaternion}.
template <class IO>
void Walk(IO& io, RosPose& p) {
  for (double* v : {&p.x, &p.y, &p.z, &p.qx, &p.qy, &p.qz, &p.qw}) io.Prim(*v);
}

template <class IO>
void WalkFloats(IO& io, std::vector<float>& v) {
  const size_t n = io.Count(v.size(), 4);
  io.Resize(v, n);
  for (float& f : v) io.Prim(f);
}

template <class IO>
void Walk(IO& io, RosScanGeometry& g) {
  for (float* f : {&g.angle_min, &g.angle_max, &g.angle_increment, &g.time_increment, &g.scan_time,
                   &g.range_min, &g.range_max}) {
    io.Prim(*f);
  }
}

// nav_msgs/Odometry {Header, string child_frame_id, PoseWithCovariance {Pose, float64[36]},
// TwistWithCovariance {Twist {Vector3, Vector3}, float64[36]}}.
template <class IO>
void Walk(IO& io, RosOdometry& m) {
  Walk(io, m.header);
  io.String(m.child_frame_id);
  Walk(io, m.pose);
  io.SkipDoubles(36 + 6 + 36);
}

// sensor_msgs/LaserScan {Header, 7 x float32, float32[] ranges, float32[] intensities}.
template <class IO>
void Walk(IO& io, RosLaserScan& m) {
  Walk(io, m.header);
  Walk(io, m.geometry);
  WalkFloats(io, m.ranges);
  WalkFloats(io, m.intensities);
}

// sensor_msgs/MultiEchoLaserScan {Header, 7 x float32, LaserEcho[] ranges, LaserEcho[]
// intensities}, LaserEcho {float32[] echoes}.
template <class IO>
void Walk(IO& io, RosMultiEchoLaserScan& m) {
  Walk(io, m.header);
  Walk(io, m.geometry);
  for (std::vector<std::vector<float>>* echoes : {&m.ranges, &m.intensities}) {
    const size_t n = io.Count(echoes->size(), 4);
    io.Resize(*echoes, n);
    for (std::vector<float>& beam : *echoes) WalkFloats(io, beam);
  }
}

// tf2_msgs/TFMessage {TransformStamped[] transforms}, TransformStamped {Header, string
// child_frame_id, Transform}.
template <class IO>
void Walk(IO& io, RosTfMessage& m) {
  const size_t n = io.Count(m.size(), 4 + 4 + 4 + 56);
  io.Resize(m, n);
  for (RosTransform& t : m) {
    Walk(io, t.header);
    io.String(t.child_frame_id);
    Walk(io, t.transform);
  }
}

template <typename M>
M Decode(Wire wire, const uint8_t* data, size_t size) {
  M m;
  WireIn in(wire, data, size);
  Walk(in, m);
  return m;
}

template <typename M>
std::vector<uint8_t> Encode(Wire wire, const M& m) {
  M copy = m;
  WireOut out(wire);
  Walk(out, copy);
  return out.Take();
}

}  // namespace

double RosPose::yaw_rad() const {
  return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

std::string NormalizeRosType(const std::string& type) {
  const size_t at = type.find("/msg/");
  if (at == std::string::npos) return type;
  return type.substr(0, at) + "/" + type.substr(at + 5);
}

RosOdometry DecodeOdometry(Wire wire, const uint8_t* data, size_t size) {
  return Decode<RosOdometry>(wire, data, size);
}
RosLaserScan DecodeLaserScan(Wire wire, const uint8_t* data, size_t size) {
  return Decode<RosLaserScan>(wire, data, size);
}
RosMultiEchoLaserScan DecodeMultiEchoLaserScan(Wire wire, const uint8_t* data, size_t size) {
  return Decode<RosMultiEchoLaserScan>(wire, data, size);
}
RosTfMessage DecodeTfMessage(Wire wire, const uint8_t* data, size_t size) {
  return Decode<RosTfMessage>(wire, data, size);
}
std::vector<uint8_t> EncodeOdometry(Wire wire, const RosOdometry& m) { return Encode(wire, m); }
std::vector<uint8_t> EncodeLaserScan(Wire wire, const RosLaserScan& m) { return Encode(wire, m); }
std::vector<uint8_t> EncodeMultiEchoLaserScan(Wire wire, const RosMultiEchoLaserScan& m) {
  return Encode(wire, m);
}
std::vector<uint8_t> EncodeTfMessage(Wire wire, const RosTfMessage& m) { return Encode(wire, m); }

}  // namespace rs
