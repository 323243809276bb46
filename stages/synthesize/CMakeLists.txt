rs_stage(synthesize DEPS rs_sim)
