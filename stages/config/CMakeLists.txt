rs_stage(config DEPS rs_registry)
