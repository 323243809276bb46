set(graph_test_sources pose_graph_test.cc graph_builder_test.cc g2o_test.cc initialize_test.cc
  robust_test.cc session_placement_test.cc densify_test.cc)
set(graph_test_deps rs_graph)
# The multi-session test uses the project's simulator and radio chain when they are built.
if(TARGET rs_sim)
  list(APPEND graph_test_sources multi_session_test.cc fused_test.cc)
  list(APPEND graph_test_deps rs_sim rs_radio)
endif()
rs_test(graph_test SOURCES ${graph_test_sources} DEPS ${graph_test_deps})
