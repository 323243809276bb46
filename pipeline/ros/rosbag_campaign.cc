#include "pipeline/ros/rosbag_campaign.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "pipeline/core/error.h"

namespace rs {
namespace {

namespace fs = std::filesystem;

constexpr char kOdometry[] = "nav_msgs/Odometry";
constexpr char kLaserScan[] = "sensor_msgs/LaserScan";
constexpr char kMultiEcho[] = "sensor_msgs/MultiEchoLaserScan";

void Count(ParseCounts* counts, const std::string& key) {
  if (counts != nullptr) ++(*counts)["rosbag." + key];
}

// tf frame names may carry a leading '/' (ROS 1 tf_prefix habit).
std::string Frame(const std::string& f) { return !f.empty() && f[0] == '/' ? f.substr(1) : f; }

Eigen::Isometry3d Iso(const RosPose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(p.x, p.y, p.z));
  t.rotate(Eigen::Quaterniond(p.qw, p.qx, p.qy, p.qz).normalized());
  return t;
}

bool Finite(const RosPose& p) {
  for (double v : {p.x, p.y, p.z, p.qx, p.qy, p.qz, p.qw}) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// "name (type), ..." sorted by name, whatever order the storage keeps.
std::string TopicList(std::vector<BagTopic> topics) {
  std::sort(topics.begin(), topics.end(),
            [](const BagTopic& a, const BagTopic& b) { return a.name < b.name; });
  std::string s;
  for (const BagTopic& t : topics) s += (s.empty() ? "" : ", ") + t.name + " (" + t.type + ")";
  return s.empty() ? "none" : s;
}

// Messages as they come out of the bag, before the campaign is put together.
struct BagData {
  std::vector<BagTopic> topics;
  Trajectory odometry, ground_truth, tf_odometry;
  std::vector<LaserScan> scans;
  std::string scan_frame;
  std::map<std::string, std::pair<std::string, Eigen::Isometry3d>> statics;  // child -> parent.
};

class BagCollector {
 public:
  BagCollector(const std::string& path, const RosbagOptions& o, Wire wire, ParseCounts* counts)
      : path_(path), o_(o), wire_(wire), counts_(counts) {
    base_ = Frame(o.base_frame.empty() ? "base_link" : o.base_frame);
  }

  void operator()(const BagMessage& m) {
    const std::string& topic = m.topic->name;
    try {
      if (topic == o_.odometry_topic && o_.odometry_source != "tf") {
        Odometry(m, &data_.odometry, true);
      } else if (topic == o_.ground_truth_topic) {
        Odometry(m, &data_.ground_truth, false);
      } else if (topic == o_.scan_topic) {
        Scan(m);
      } else if (topic == o_.tf_static_topic) {
        Transforms(m, true);
      } else if (topic == o_.tf_topic && o_.odometry_source != "topic") {
        Transforms(m, false);
      }
    } catch (const WireError& e) {
      throw InputError(path_, 0, "topic '" + topic + "' (" + m.topic->type + "): " + e.what());
    }
  }
  BagData Take() { return std::move(data_); }

 private:
  void Expect(const BagMessage& m, const std::string& type) const {
    if (m.topic->type != type) {
      throw InputError(
          path_, 0, "topic '" + m.topic->name + "': expected " + type + ", found " + m.topic->type);
    }
  }
  double Time(const BagMessage& m, const RosHeader& h) const {
    return o_.time_source == "header" ? h.stamp_s() : 1e-9 * static_cast<double>(m.record_time_ns);
  }
  // Appends a pose unless its time does not increase on its topic.
  void Append(const std::string& topic, double t_s, const RosPose& p, Trajectory* out) {
    if (!Finite(p)) throw InputError(path_, 0, "topic '" + topic + "': non-finite pose");
    if (!out->empty() && !(t_s > out->back().t_s)) {
      Count(counts_, "out_of_order:" + topic);
      return;
    }
    out->push_back({t_s, Se2(p.x, p.y, p.yaw_rad())});
    Count(counts_, topic);
  }
  void Odometry(const BagMessage& m, Trajectory* out, bool check_frame) {
    Expect(m, kOdometry);
    const RosOdometry odom = DecodeOdometry(wire_, m.data, m.size);
    if (check_frame && !o_.base_frame.empty() &&
        Frame(odom.child_frame_id) != Frame(o_.base_frame)) {
      throw InputError(path_, 0,
                       "topic '" + m.topic->name + "': child_frame_id '" + odom.child_frame_id +
                           "', expected '" + o_.base_frame + "'");
    }
    Append(m.topic->name, Time(m, odom.header), odom.pose, out);
  }
  void Transforms(const BagMessage& m, bool is_static) {
    if (m.topic->type != "tf2_msgs/TFMessage" && m.topic->type != "tf/tfMessage") {
      Expect(m, "tf2_msgs/TFMessage");
    }
    for (const RosTransform& t : DecodeTfMessage(wire_, m.data, m.size)) {
      const std::string parent = Frame(t.header.frame_id), child = Frame(t.child_frame_id);
      if (is_static) {
        if (!Finite(t.transform)) throw InputError(path_, 0, "tf_static: non-finite transform");
        data_.statics[child] = {parent, Iso(t.transform)};
      } else if (parent == Frame(o_.odom_frame) && child == base_) {
        Append(m.topic->name + ":" + parent + "->" + child, Time(m, t.header), t.transform,
               &data_.tf_odometry);
      }
    }
  }
  void Scan(const BagMessage& m) {
    LaserScan s;
    RosHeader header;
    RosScanGeometry g;
    if (m.topic->type == kLaserScan) {
      RosLaserScan scan = DecodeLaserScan(wire_, m.data, m.size);
      header = scan.header;
      g = scan.geometry;
      s.ranges_m = std::move(scan.ranges);
    } else if (m.topic->type == kMultiEcho) {
      const RosMultiEchoLaserScan scan = DecodeMultiEchoLaserScan(wire_, m.data, m.size);
      header = scan.header;
      g = scan.geometry;
      s.ranges_m = PickEchoes(m.topic->name, scan);
    } else {
      throw InputError(path_, 0,
                       "topic '" + m.topic->name + "': expected " + kLaserScan + " or " +
                           kMultiEcho + ", found " + m.topic->type);
    }
    s.t_s = Time(m, header);
    s.angle_min_rad = g.angle_min;
    s.angle_increment_rad = g.angle_increment;
    s.range_min_m = g.range_min;
    s.range_max_m = g.range_max;
    if (!(s.angle_increment_rad != 0.0) || !(s.range_max_m > s.range_min_m)) {
      throw InputError(path_, 0,
                       "topic '" + m.topic->name + "': bad geometry (angle_increment " +
                           std::to_string(s.angle_increment_rad) + ", range " +
                           std::to_string(s.range_min_m) + ".." + std::to_string(s.range_max_m) +
                           ")");
    }
    if (data_.scans.empty()) data_.scan_frame = Frame(header.frame_id);
    if (!data_.scans.empty() && !(s.t_s > data_.scans.back().t_s)) {
      Count(counts_, "out_of_order:" + m.topic->name);
      return;
    }
    data_.scans.push_back(std::move(s));
    Count(counts_, m.topic->name);
  }
  // One range per beam: the first, last or strongest echo (NaN, i.e. no return, for a beam
  // without echoes).
  std::vector<float> PickEchoes(const std::string& topic, const RosMultiEchoLaserScan& scan) {
    const bool strongest = o_.multi_echo == "strongest";
    if (strongest && scan.intensities.size() != scan.ranges.size()) {
      throw InputError(path_, 0,
                       "topic '" + topic +
                           "': multi_echo strongest needs intensities "
                           "for every beam (" +
                           std::to_string(scan.intensities.size()) + " of " +
                           std::to_string(scan.ranges.size()) + ")");
    }
    std::vector<float> out(scan.ranges.size(), std::nanf(""));
    for (size_t k = 0; k < scan.ranges.size(); ++k) {
      const std::vector<float>& echoes = scan.ranges[k];
      if (echoes.empty()) continue;
      size_t pick = o_.multi_echo == "last" ? echoes.size() - 1 : 0;
      if (strongest) {
        const std::vector<float>& in = scan.intensities[k];
        if (in.size() != echoes.size()) {
          throw InputError(path_, 0,
                           "topic '" + topic + "': beam " + std::to_string(k) + " has " +
                               std::to_string(echoes.size()) + " echoes and " +
                               std::to_string(in.size()) + " intensities");
        }
        pick = static_cast<size_t>(std::max_element(in.begin(), in.end()) - in.begin());
      }
      out[k] = echoes[pick];
    }
    return out;
  }

  std::string path_;
  const RosbagOptions& o_;
  Wire wire_;
  ParseCounts* counts_;
  std::string base_;
  BagData data_;
};

bool HasTopic(const std::vector<BagTopic>& topics, const std::string& name) {
  return std::any_of(topics.begin(), topics.end(),
                     [&](const BagTopic& t) { return t.name == name; });
}

// base_from_frame through the static transforms, walking from `frame` up to `base`.
bool StaticChain(const BagData& d, const std::string& base, const std::string& frame,
                 Eigen::Isometry3d* base_from_frame) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  std::string f = frame;
  for (int depth = 0; depth < 64 && f != base; ++depth) {
    const auto up = d.statics.find(f);
    if (up == d.statics.end()) return false;
    t = up->second.second * t;
    f = up->second.first;
  }
  if (f != base) return false;
  *base_from_frame = t;
  return true;
}

Se2 LaserMount(const std::string& path, const RosbagOptions& o, const BagData& d,
               ParseCounts* counts) {
  const Se2 from_config(o.robot_from_laser[0], o.robot_from_laser[1], o.robot_from_laser[2]);
  if (o.laser_mount == "config" || d.scans.empty()) return from_config;
  const std::string base = Frame(o.base_frame.empty() ? "base_link" : o.base_frame);
  Eigen::Isometry3d t;
  if (!StaticChain(d, base, d.scan_frame, &t)) {
    if (o.laser_mount == "tf_static") {
      throw InputError(path, 0,
                       "laser_mount tf_static: no static transforms from '" + base +
                           "' to the scans' frame '" + d.scan_frame + "' on " + o.tf_static_topic);
    }
    Count(counts, "laser_mount:config");
    return from_config;
  }
  // A 2D pipeline needs the scan plane level: the laser's z axis within 10 deg of the base's.
  const Eigen::Vector3d z = t.rotation() * Eigen::Vector3d::UnitZ();
  if (z.z() < std::cos(10.0 * M_PI / 180.0)) {
    throw InputError(path, 0,
                     "tf_static: the laser frame '" + d.scan_frame + "' is tilted " +
                         std::to_string(std::acos(std::clamp(z.z(), -1.0, 1.0)) * 180 / M_PI) +
                         " deg from '" + base + "' (a level, upright 2D laser is needed)");
  }
  const Eigen::Vector3d x = t.rotation() * Eigen::Vector3d::UnitX();
  Count(counts, "laser_mount:tf_static");
  return Se2(t.translation().x(), t.translation().y(), std::atan2(x.y(), x.x()));
}

void RequireTopic(const std::string& path, const std::vector<BagTopic>& topics,
                  const std::string& what, const std::string& name) {
  if (!HasTopic(topics, name)) {
    throw InputError(
        path, 0,
        what + " topic '" + name + "' is not in the bag; its topics: " + TopicList(topics));
  }
}

Trajectory ChooseOdometry(const std::string& path, const RosbagOptions& o, BagData& d,
                          ParseCounts* counts) {
  const bool have_topic = !o.odometry_topic.empty() && HasTopic(d.topics, o.odometry_topic);
  if (o.odometry_source == "topic" || (o.odometry_source == "auto" && have_topic)) {
    RequireTopic(path, d.topics, "odometry", o.odometry_topic);
    if (d.odometry.empty()) {
      throw InputError(path, 0, "no nav_msgs/Odometry messages on '" + o.odometry_topic + "'");
    }
    return std::move(d.odometry);
  }
  if (d.tf_odometry.empty()) {
    const std::string base = o.base_frame.empty() ? "base_link" : o.base_frame;
    throw InputError(
        path, 0,
        "no odometry: " +
            (o.odometry_source == "auto" ? "topic '" + o.odometry_topic + "' is not in the bag and "
                                         : std::string()) +
            "no '" + o.odom_frame + "' -> '" + base + "' transforms on '" + o.tf_topic +
            "'; its topics: " + TopicList(d.topics));
  }
  Count(counts, "odometry_source:tf");
  return std::move(d.tf_odometry);
}

std::vector<uint8_t> OdometryMessage(const StampedPose& p, const std::string& child) {
  RosOdometry m;
  m.header.stamp_ns = std::llround(p.t_s * 1e9);
  m.header.frame_id = "odom";
  m.child_frame_id = child;
  m.pose.x = p.world_from_robot.x();
  m.pose.y = p.world_from_robot.y();
  m.pose.qz = std::sin(p.world_from_robot.theta() / 2);
  m.pose.qw = std::cos(p.world_from_robot.theta() / 2);
  return EncodeOdometry(Wire::kCdr, m);
}

// The campaign name: the bag directory's name, or the storage file's stem.
std::string BagName(const std::string& path) {
  fs::path p = fs::path(path).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  if (p.filename() == "metadata.yaml") p = p.parent_path();
  return fs::is_directory(p) || p.extension().empty() ? p.filename().string() : p.stem().string();
}

}  // namespace

Campaign ReadBagCampaign(BagReader& bag, const std::string& path, const RosbagOptions& options,
                         ParseCounts* counts) {
  std::set<std::string> wanted;
  for (const std::string* t :
       {&options.odometry_topic, &options.scan_topic, &options.ground_truth_topic,
        &options.tf_topic, &options.tf_static_topic}) {
    if (!t->empty()) wanted.insert(*t);
  }
  BagCollector collect(path, options, bag.wire(), counts);
  bag.Read(wanted, [&](const BagMessage& m) { collect(m); });
  BagData d = collect.Take();
  d.topics = bag.Topics();
  if (!options.scan_topic.empty()) RequireTopic(path, d.topics, "scan", options.scan_topic);
  if (!options.ground_truth_topic.empty()) {
    RequireTopic(path, d.topics, "ground truth", options.ground_truth_topic);
  }
  Campaign c;
  c.name = BagName(path);
  c.odometry = ChooseOdometry(path, options, d, counts);
  c.ground_truth = std::move(d.ground_truth);
  c.robot_from_lidar = LaserMount(path, options, d, counts);
  for (LaserScan& s : d.scans) s.robot_from_sensor = c.robot_from_lidar;
  c.scans = std::move(d.scans);
  return c;
}

Campaign ReadRosbag(const std::string& path, const RosbagOptions& options, ParseCounts* counts) {
  if (!fs::exists(path)) throw InputError(path, 0, "bag not found");
  std::unique_ptr<BagReader> bag = OpenBag(path);
  return ReadBagCampaign(*bag, path, options, counts);
}

Campaign LoadRosbagCampaign(const std::string& input, const ParseOptions& options,
                            ParseCounts* counts) {
  Campaign c = ReadRosbag(input, options.rosbag, counts);
  FinishCampaign(input, options, &c, counts);
  return c;
}

void WriteCampaignRosbag2(const Campaign& campaign, const std::string& dir,
                          const std::string& storage, const std::string& compression) {
  Rosbag2Writer w(dir, storage, compression);
  w.AddTopic("/odom", "nav_msgs/msg/Odometry");
  if (!campaign.ground_truth.empty()) w.AddTopic("/ground_truth", "nav_msgs/msg/Odometry");
  w.AddTopic("/scan", "sensor_msgs/msg/LaserScan");
  w.AddTopic("/tf_static", "tf2_msgs/msg/TFMessage");
  RosTransform mount;
  mount.header.frame_id = "base_link";
  mount.child_frame_id = "laser";
  mount.transform.x = campaign.robot_from_lidar.x();
  mount.transform.y = campaign.robot_from_lidar.y();
  mount.transform.qz = std::sin(campaign.robot_from_lidar.theta() / 2);
  mount.transform.qw = std::cos(campaign.robot_from_lidar.theta() / 2);
  const double t0_s = std::min(campaign.odometry.empty() ? 0.0 : campaign.odometry.front().t_s,
                               campaign.scans.empty() ? 0.0 : campaign.scans.front().t_s);
  w.Write("/tf_static", std::llround(t0_s * 1e9), EncodeTfMessage(Wire::kCdr, {mount}));
  // Merge the three streams by time, as a recorder would.
  size_t io = 0, ig = 0, is = 0;
  const auto t_of = [](const auto& v, size_t i) {
    return i < v.size() ? v[i].t_s : std::numeric_limits<double>::infinity();
  };
  while (io < campaign.odometry.size() || ig < campaign.ground_truth.size() ||
         is < campaign.scans.size()) {
    const double to = t_of(campaign.odometry, io), tg = t_of(campaign.ground_truth, ig),
                 ts = t_of(campaign.scans, is);
    if (to <= tg && to <= ts) {
      w.Write("/odom", std::llround(to * 1e9),
              OdometryMessage(campaign.odometry[io++], "base_link"));
    } else if (tg <= ts) {
      w.Write("/ground_truth", std::llround(tg * 1e9),
              OdometryMessage(campaign.ground_truth[ig++], "base_link"));
    } else {
      const LaserScan& s = campaign.scans[is++];
      RosLaserScan m;
      m.header.stamp_ns = std::llround(s.t_s * 1e9);
      m.header.frame_id = "laser";
      m.geometry.angle_min = static_cast<float>(s.angle_min_rad);
      m.geometry.angle_increment = static_cast<float>(s.angle_increment_rad);
      m.geometry.angle_max = static_cast<float>(
          s.angle_min_rad + s.angle_increment_rad * (static_cast<double>(s.ranges_m.size()) - 1));
      m.geometry.range_min = static_cast<float>(s.range_min_m);
      m.geometry.range_max = static_cast<float>(s.range_max_m);
      m.ranges = s.ranges_m;
      w.Write("/scan", m.header.stamp_ns, EncodeLaserScan(Wire::kCdr, m));
    }
  }
  w.Close();
}

}  // namespace rs
