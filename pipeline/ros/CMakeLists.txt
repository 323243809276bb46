# ROS bags. ROS 2 (rosbag2: sqlite3 and MCAP storage) is always built, on libsqlite3, libzstd
# and liblz4; ROS 1 .bag reading is optional. Debian 12's librosbag-storage-dev has a broken pkg-config file
# and its CMake config runs ament's python, so the headers and libraries are found directly;
# rostime, roscpp_serialization and cpp_common must be linked explicitly.
find_path(RS_ROSBAG_INCLUDE_DIR rosbag/bag.h)
find_path(RS_NAV_MSGS_INCLUDE_DIR nav_msgs/Odometry.h)
find_path(RS_SENSOR_MSGS_INCLUDE_DIR sensor_msgs/LaserScan.h)
# rosbag/bag.h includes pluginlib, class_loader, rcpputils, rcutils and ament_index_cpp, which
# Debian installs ROS2-style one directory deeper (/usr/include/<name>/<name>/).
set(RS_ROS_INCLUDE_DIRS)
foreach(pkg pluginlib class_loader rcpputils rcutils ament_index_cpp)
  find_path(RS_${pkg}_INCLUDE_DIR ${pkg} PATH_SUFFIXES ${pkg} NO_DEFAULT_PATH PATHS /usr/include
            /usr/local/include)
  list(APPEND RS_ROS_INCLUDE_DIRS ${RS_${pkg}_INCLUDE_DIR})
endforeach()
set(RS_ROS_LIBRARIES)
set(RS_ROS_FOUND ON)
foreach(dir RS_ROSBAG_INCLUDE_DIR RS_NAV_MSGS_INCLUDE_DIR RS_SENSOR_MSGS_INCLUDE_DIR
            RS_pluginlib_INCLUDE_DIR RS_class_loader_INCLUDE_DIR RS_rcpputils_INCLUDE_DIR
            RS_rcutils_INCLUDE_DIR RS_ament_index_cpp_INCLUDE_DIR)
  if(NOT ${dir})
    set(RS_ROS_FOUND OFF)
  endif()
endforeach()
foreach(lib rosbag_storage rostime roscpp_serialization cpp_common console_bridge)
  find_library(RS_ROS_${lib}_LIBRARY ${lib})
  if(RS_ROS_${lib}_LIBRARY)
    list(APPEND RS_ROS_LIBRARIES ${RS_ROS_${lib}_LIBRARY})
  else()
    set(RS_ROS_FOUND OFF)
  endif()
endforeach()
option(RADIOSLAM_WITH_ROS "Build ROS1 bag reading (.bag files)" ${RS_ROS_FOUND})
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(RS_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(RS_LZ4 REQUIRED IMPORTED_TARGET liblz4)
set(RS_ROS_SOURCES ros_messages.cc rosbag2.cc mcap.cc rosbag_campaign.cc)
if(RADIOSLAM_WITH_ROS)
  if(NOT RS_ROS_FOUND)
    message(FATAL_ERROR "RADIOSLAM_WITH_ROS=ON but the ROS1 packages are missing: run "
                        "scripts/install-deps.sh (librosbag-storage-dev, libnav-msgs-dev, "
                        "libsensor-msgs-dev)")
  endif()
  rs_library(rs_ros SOURCES ${RS_ROS_SOURCES} rosbag1.cc
             DEPS rs_io SQLite::SQLite3 PkgConfig::RS_ZSTD PkgConfig::RS_LZ4 ZLIB::ZLIB
                  ${RS_ROS_LIBRARIES})
  # PUBLIC for the tests, which write ROS 1 bags; pipeline/ros headers include no ROS header.
  target_include_directories(rs_ros SYSTEM PUBLIC ${RS_ROSBAG_INCLUDE_DIR}
                             ${RS_NAV_MSGS_INCLUDE_DIR} ${RS_SENSOR_MSGS_INCLUDE_DIR}
                             ${RS_ROS_INCLUDE_DIRS})
  target_compile_definitions(rs_ros PUBLIC RS_HAVE_ROS1=1)
  message(STATUS "radioslam: ROS 1 and ROS 2 bag reading enabled")
else()
  rs_library(rs_ros SOURCES ${RS_ROS_SOURCES} rosbag1_none.cc
             DEPS rs_io SQLite::SQLite3 PkgConfig::RS_ZSTD PkgConfig::RS_LZ4 ZLIB::ZLIB)
  message(STATUS "radioslam: ROS 2 bag reading enabled, ROS 1 disabled (RADIOSLAM_WITH_ROS=OFF)")
endif()
