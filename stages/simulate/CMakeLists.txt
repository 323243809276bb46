rs_stage(simulate DEPS rs_sim)
