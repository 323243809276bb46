if(TARGET rs_ros)
  rs_test(ros_test SOURCES rosbag_test.cc DEPS rs_ros)
endif()
