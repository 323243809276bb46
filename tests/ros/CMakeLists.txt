rs_test(ros_test SOURCES rosbag_test.cc rosbag2_test.cc DEPS rs_ros)
add_dependencies(ros_test rs-parse)  # RsParseExitsTwoOnAMissingTopic runs it.
# Format conversion helper for the ROS 2 Intel check (docs/formats.md, "ROS bags").
add_executable(campaign_to_rosbag2 campaign_to_rosbag2.cc)
target_link_libraries(campaign_to_rosbag2 PRIVATE rs_ros)
