rs_stage(optimize DEPS rs_graph)
