rs_test(configs_test SOURCES configs_test.cc stage_test.cc DEPS rs_registry)
if(RADIOSLAM_WITH_LIDAR)
  target_compile_definitions(configs_test PRIVATE RS_WITH_LIDAR)
endif()

# make-level tests on the small world (tests/stages/make_test.sh): incremental behaviour and
# stage exit codes, determinism across OUT paths, kill -9 at random points, a campaign
# without ground truth, a campaign without radio. They compare with the pipeline.small
# fixture's run.
if(RADIOSLAM_WITH_LIDAR)
  foreach(t incremental determinism kill campaign noradio)
    add_test(NAME stages.make_${t}
      COMMAND ${PROJECT_SOURCE_DIR}/tests/stages/make_test.sh ${t} ${PROJECT_SOURCE_DIR}
        ${PROJECT_BINARY_DIR})
    set_tests_properties(stages.make_${t} PROPERTIES FIXTURES_REQUIRED world_small TIMEOUT 900
      ENVIRONMENT "MAKEFLAGS=;MAKELEVEL=;MFLAGS=")
  endforeach()
endif()

# The malformed-input corpus runs the stage executables (all built by `make test`).
if(RADIOSLAM_WITH_LIDAR)
  rs_test(malformed_test SOURCES malformed_test.cc)
endif()
