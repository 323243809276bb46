// ROS 1 bags through Debian's librosbag_storage: the serialized bytes of each message are
// copied out and decoded by ros_messages.cc (Wire::kRos1), so no message headers are needed.
#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <map>

#include "pipeline/core/error.h"
#include "pipeline/ros/bag_reader.h"

namespace rs {
namespace {

class Ros1Bag : public BagReader {
 public:
  explicit Ros1Bag(const std::string& path) : path_(path) {
    try {
      bag_.open(path, rosbag::bagmode::Read);
      rosbag::View all(bag_);
      for (const rosbag::ConnectionInfo* c : all.getConnections()) {
        topics_.emplace(c->topic, BagTopic{c->topic, NormalizeRosType(c->datatype)});
      }
    } catch (const rosbag::BagException& e) {
      throw InputError(path, 0,
                       std::string("cannot read ROS 1 bag: ") + e.what() +
                           " (ROS 2 bags are directories with metadata.yaml, or "
                           ".db3 / .mcap files)");
    }
  }
  Wire wire() const override { return Wire::kRos1; }
  std::vector<BagTopic> Topics() const override {
    std::vector<BagTopic> out;
    for (const auto& [name, t] : topics_) out.push_back(t);
    return out;
  }
  void Read(const std::set<std::string>& topics,
            const std::function<void(const BagMessage&)>& on_message) override {
    std::vector<std::string> wanted(topics.begin(), topics.end());
    std::vector<uint8_t> buffer;
    try {
      rosbag::View view(bag_, rosbag::TopicQuery(wanted));
      for (const rosbag::MessageInstance& m : view) {
        buffer.resize(m.size());
        ros::serialization::OStream stream(buffer.data(), static_cast<uint32_t>(buffer.size()));
        m.write(stream);
        const auto t = topics_.find(m.getTopic());
        if (t == topics_.end()) continue;
        on_message(
            {&t->second, static_cast<int64_t>(m.getTime().toNSec()), buffer.data(), buffer.size()});
      }
    } catch (const rosbag::BagException& e) {
      throw InputError(path_, 0, std::string("cannot read ROS 1 bag: ") + e.what());
    }
  }

 private:
  std::string path_;
  rosbag::Bag bag_;
  std::map<std::string, BagTopic> topics_;
};

}  // namespace

std::unique_ptr<BagReader> OpenRosbag1(const std::string& path) {
  return std::make_unique<Ros1Bag>(path);
}

}  // namespace rs
