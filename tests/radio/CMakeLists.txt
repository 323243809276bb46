rs_test(radio_test SOURCES fingerprint_test.cc model_test.cc loops_test.cc radio_map_test.cc
        DEPS rs_radio)
