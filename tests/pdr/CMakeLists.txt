rs_test(pdr_test SOURCES pdr_test.cc DEPS rs_pdr)
