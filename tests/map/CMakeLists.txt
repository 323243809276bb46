rs_test(map_test SOURCES occupancy_test.cc radio_grid_test.cc DEPS rs_map rs_radio_plots)
