rs_stage(train DEPS rs_radio_plots)
