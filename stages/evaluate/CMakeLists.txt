rs_stage(evaluate DEPS rs_eval)
