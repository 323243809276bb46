rs_stage(config DEPS rs_io)
