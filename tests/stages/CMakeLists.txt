rs_test(configs_test SOURCES configs_test.cc DEPS rs_registry)
if(RADIOSLAM_WITH_LIDAR)
  target_compile_definitions(configs_test PRIVATE RS_WITH_LIDAR)
endif()
