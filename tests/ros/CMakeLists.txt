rs_test(ros_test SOURCES rosbag_test.cc rosbag2_test.cc DEPS rs_ros)
