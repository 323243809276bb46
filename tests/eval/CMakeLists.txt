rs_test(eval_test SOURCES trajectory_error_test.cc evaluate_test.cc outliers_test.cc
  map_quality_test.cc DEPS rs_eval)
