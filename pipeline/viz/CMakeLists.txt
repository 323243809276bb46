rs_library(rs_viz SOURCES plot.cc DEPS rs_io rs_opencv)
