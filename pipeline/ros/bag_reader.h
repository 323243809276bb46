// Raw message access to ROS bags, independent of the ROS libraries for ROS 2:
//   ROS 1  .bag files (through Debian's librosbag_storage; only when RS_HAVE_ROS1),
//   ROS 2  rosbag2 directories (metadata.yaml + storage files), or one storage file:
//          sqlite3 (.db3: tables topics and messages, rosbag2_storage_default_plugins) or
//          MCAP (.mcap: https://mcap.dev/spec, chunks uncompressed, zstd or lz4).
// Messages come in storage order with their record time; the caller decodes the payload
// (ros_messages.h). Unreadable input throws InputError naming the file.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "pipeline/ros/ros_messages.h"

namespace rs {

struct BagTopic {
  std::string name;
  std::string type;  // NormalizeRosType: "nav_msgs/Odometry".
};

struct BagMessage {
  const BagTopic* topic = nullptr;
  int64_t record_time_ns = 0;  // When the recorder got it (bag time / log_time).
  const uint8_t* data = nullptr;
  size_t size = 0;
};

class BagReader {
 public:
  virtual ~BagReader() = default;
  virtual Wire wire() const = 0;
  // Calls `on_message` for every message on one of `topics`, in storage order.
  virtual void Read(const std::set<std::string>& topics,
                    const std::function<void(const BagMessage&)>& on_message) = 0;
  // Every topic of the bag (for MCAP: complete only after Read, which meets the channels).
  virtual std::vector<BagTopic> Topics() const = 0;
};

// True for a path a ROS 2 reader takes: a directory with metadata.yaml, a metadata.yaml, a
// .db3 or a .mcap file.
bool IsRosbag2Path(const std::string& path);

// Opens a ROS 2 bag (see IsRosbag2Path); a bag split over several files reads them in the
// order of metadata.yaml's relative_file_paths.
std::unique_ptr<BagReader> OpenRosbag2(const std::string& path);

// Opens a ROS 1 .bag; throws InputError when rs was built without the ROS 1 libraries.
std::unique_ptr<BagReader> OpenRosbag1(const std::string& path);

// Opens either (IsRosbag2Path decides).
std::unique_ptr<BagReader> OpenBag(const std::string& path);

// Writes a ROS 2 bag directory (for tests and format conversion): metadata.yaml and one
// storage file <dir>/<name>_0.db3 or .mcap. Messages must be CDR (ros_messages.h Encode*).
class Rosbag2Writer {
 public:
  // storage: "sqlite3" | "mcap"; compression (MCAP chunks only): "" | "zstd" | "lz4".
  Rosbag2Writer(const std::string& dir, const std::string& storage,
                const std::string& compression = "");
  ~Rosbag2Writer();
  void AddTopic(const std::string& name, const std::string& ros2_type);
  void Write(const std::string& topic, int64_t record_time_ns, const std::vector<uint8_t>& cdr);
  void Close();  // Flushes the storage and writes metadata.yaml.

  class Storage;

 private:
  std::string dir_, storage_id_, file_;
  std::unique_ptr<Storage> storage_;
  std::vector<std::pair<std::string, std::string>> topics_;
  std::vector<long long> counts_;
  int64_t first_ns_ = 0, last_ns_ = 0;
  bool closed_ = false;
};

// MCAP pieces (mcap.cc), shared by the rosbag2 reader and writer.
std::unique_ptr<BagReader> OpenMcap(const std::string& path);
std::unique_ptr<Rosbag2Writer::Storage> CreateMcapStorage(const std::string& path,
                                                          const std::string& compression);

class Rosbag2Writer::Storage {
 public:
  virtual ~Storage() = default;
  virtual void AddTopic(int id, const std::string& name, const std::string& type) = 0;
  virtual void Write(int id, int64_t record_time_ns, const std::vector<uint8_t>& data) = 0;
  virtual void Close() = 0;
};

}  // namespace rs
