rs_test(viz_test SOURCES plot_test.cc png_test.cc DEPS rs_viz)
