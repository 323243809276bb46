# Map layer: occupancy grids, map_server export, the rasterize stage's library.
rs_library(rs_map SOURCES occupancy.cc rasterize.cc DEPS rs_lidar rs_viz)
