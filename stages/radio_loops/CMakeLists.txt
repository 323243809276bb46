rs_stage(radio_loops DEPS rs_radio)
