rs_library(rs_graph
  SOURCES pose_graph.cc initialize.cc graph_builder.cc g2o.cc optimize.cc robust.cc
    session_placement.cc densify.cc fused.cc
  DEPS rs_io rs_radio Ceres::ceres)
