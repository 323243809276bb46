// Built when the ROS 1 libraries are not: .bag files are refused with a clear message.
#include "pipeline/core/error.h"
#include "pipeline/ros/bag_reader.h"

namespace rs {

std::unique_ptr<BagReader> OpenRosbag1(const std::string& path) {
  throw InputError(path, 0,
                   "a ROS 1 .bag, but rs-parse was built without the ROS 1 libraries "
                   "(librosbag-storage-dev); ROS 2 bags (metadata.yaml, .db3, .mcap) are read");
}

}  // namespace rs
