rs_stage(rasterize DEPS rs_map rs_eval)
