rs_test(configs_test SOURCES configs_test.cc DEPS rs_registry)
