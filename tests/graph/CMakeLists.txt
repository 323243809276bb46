rs_test(graph_test SOURCES pose_graph_test.cc graph_builder_test.cc g2o_test.cc initialize_test.cc
        robust_test.cc session_placement_test.cc DEPS rs_graph)
