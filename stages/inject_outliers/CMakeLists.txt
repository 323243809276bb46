rs_stage(inject_outliers DEPS rs_eval)
