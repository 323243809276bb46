set(radio_test_sources fingerprint_test.cc model_test.cc loops_test.cc radio_map_test.cc
  consistency_test.cc place_index_test.cc)
set(radio_test_deps rs_radio_plots)
# The end-to-end test uses the project's simulator when its library is part of the build.
if(TARGET rs_sim)
  list(APPEND radio_test_sources simulated_test.cc)
  list(APPEND radio_test_deps rs_sim)
endif()
rs_test(radio_test SOURCES ${radio_test_sources} DEPS ${radio_test_deps})
