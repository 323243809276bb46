rs_test(configs_test SOURCES configs_test.cc DEPS rs_registry)
if(RADIOSLAM_WITH_LIDAR)
  target_compile_definitions(configs_test PRIVATE RS_WITH_LIDAR)
endif()
# The malformed-input corpus runs the stage executables (all built by `make test`).
if(RADIOSLAM_WITH_LIDAR)
  rs_test(malformed_test SOURCES malformed_test.cc)
endif()
