rs_library(rs_radio
  SOURCES fingerprint.cc similarity.cc model.cc model_io.cc loops.cc place_index.cc consistency.cc radio_map.cc
  DEPS rs_io)
# The PNG plots (OpenCV imgcodecs): only the stages that write images link them.
rs_library(rs_radio_plots SOURCES radio_plots.cc DEPS rs_radio rs_viz)
