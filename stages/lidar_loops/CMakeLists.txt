rs_stage(lidar_loops DEPS rs_lidar)
