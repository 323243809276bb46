rs_stage(radio_map DEPS rs_radio_plots)
