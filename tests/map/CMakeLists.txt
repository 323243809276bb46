rs_test(map_test SOURCES occupancy_test.cc DEPS rs_map)
