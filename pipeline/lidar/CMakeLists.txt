# LiDAR layer: scan preparation, keyframes, 2D point-to-line ICP, correlative search,
# ICP odometry chain and LiDAR loop closures. No PCL here (PCL only in benchmarks/).
rs_library(rs_lidar
  SOURCES kdtree2d.cc scan_prep.cc icp.cc correlative.cc branch_bound.cc keyframes_io.cc
          lidar_odometry.cc
          lidar_loops.cc
  DEPS rs_io)
