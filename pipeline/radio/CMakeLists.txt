rs_library(rs_radio
  SOURCES fingerprint.cc similarity.cc model.cc model_io.cc loops.cc consistency.cc radio_map.cc radio_plots.cc
  DEPS rs_io rs_viz)
