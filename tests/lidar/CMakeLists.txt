rs_test(lidar_test SOURCES icp_test.cc scan_prep_test.cc loops_test.cc odometry_test.cc
        lidar_loops_test.cc branch_bound_test.cc
        DEPS rs_lidar)
