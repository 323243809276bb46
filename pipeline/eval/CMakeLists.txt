rs_library(rs_eval SOURCES trajectory_error.cc evaluate.cc overlay.cc outliers.cc map_quality.cc
  DEPS rs_io rs_viz rs_map)
