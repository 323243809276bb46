rs_stage(lidar_odometry DEPS rs_lidar)
