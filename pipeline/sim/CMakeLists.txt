find_package(Threads REQUIRED)  # The radio simulation runs on simulate.threads threads.
rs_library(rs_sim
  SOURCES floor_plan.cc world.cc geometry.cc route.cc odometry.cc radio_model.cc lidar_sim.cc
          simulate.cc synthesize.cc
  DEPS rs_io Threads::Threads)
