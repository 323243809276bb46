# Map layer: occupancy grids, map_server export, map quality, the rasterize stage's library.
rs_library(rs_map SOURCES occupancy.cc map_quality.cc rasterize.cc DEPS rs_lidar rs_viz)
