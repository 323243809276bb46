rs_test(sim_test SOURCES world_test.cc geometry_test.cc radio_test.cc odometry_test.cc
        lidar_test.cc simulate_test.cc synthesize_test.cc DEPS rs_sim)
