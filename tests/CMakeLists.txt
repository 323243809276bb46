# rs_test(NAME SOURCES ... DEPS ...): one GoogleTest binary per pipeline layer.
function(rs_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    RS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600 ${ARG_PROPERTIES})
endfunction()

find_package(Threads REQUIRED)  # core/parallel.h
rs_test(core_test SOURCES core/se2_test.cc core/trajectory_test.cc core/sha256_test.cc
        core/error_test.cc core/align_test.cc core/parallel_test.cc DEPS rs_core Threads::Threads)
rs_test(io_test SOURCES io/formats_test.cc io/config_test.cc io/campaign_test.cc io/carmen_test.cc io/ilc20_test.cc io/radio_csv_test.cc io/atomic_file_test.cc DEPS rs_io)

foreach(layer viz pdr ros sim radio lidar graph map eval stages fuzz arch)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# End-to-end regression on the sample worlds: the Makefile pipeline with the stages just
# built (fixtures run_small / run_building), then assertions on its outputs
# (tests/stages/regression_test.cc).
if(RADIOSLAM_WITH_LIDAR)
  foreach(world small building)
    add_test(NAME pipeline.${world}
      COMMAND make -C ${PROJECT_SOURCE_DIR} --no-print-directory pipeline
        BUILD=${PROJECT_BINARY_DIR} WORLD=data/worlds/${world}.yaml
        OUT=${PROJECT_BINARY_DIR}/regression/${world})
    set_tests_properties(pipeline.${world} PROPERTIES
      FIXTURES_SETUP "sample_worlds;world_${world}" TIMEOUT 1500
      ENVIRONMENT "MAKEFLAGS=;MAKELEVEL=;MFLAGS=")
  endforeach()
  rs_test(regression_test SOURCES stages/regression_test.cc DEPS rs_io
    PROPERTIES FIXTURES_REQUIRED sample_worlds)
endif()

# rs-optimize --g2o on a small graph with a distance edge, and its exit-2 errors.
add_test(NAME stage.optimize_g2o
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/optimize_g2o_test.sh
    ${PROJECT_BINARY_DIR}/bin ${PROJECT_BINARY_DIR}/stage_optimize_g2o)
set_tests_properties(stage.optimize_g2o PROPERTIES PASS_REGULAR_EXPRESSION "^ok")

# lidar/traj_icp.json is planned only where a stage reads it (lidar_loops.chain_seed, RADIO=0).
if(RADIOSLAM_WITH_LIDAR)
  add_test(NAME stages.chain_seed_plan
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stages/chain_seed_test.sh ${PROJECT_SOURCE_DIR}
      ${PROJECT_BINARY_DIR})
  set_tests_properties(stages.chain_seed_plan PROPERTIES PASS_REGULAR_EXPRESSION "^ok"
    ENVIRONMENT "MAKEFLAGS=;MAKELEVEL=;MFLAGS=")
endif()

# Real smartphone traces (ILC 2.0, ../shared): WiFi SLAM with PDR odometry. Skipped (exit 77)
# when the shared datasets are absent.
set(RS_ILC20_DIR ${PROJECT_SOURCE_DIR}/../shared/datasets/ilc20-site1-F1)
add_test(NAME pipeline.ilc20
  COMMAND sh -c "if [ ! -d '${RS_ILC20_DIR}' ]; then echo 'skipped: ${RS_ILC20_DIR} is absent'; exit 77; fi; \
    exec make -C '${PROJECT_SOURCE_DIR}' --no-print-directory pipeline BUILD='${PROJECT_BINARY_DIR}' \
    CAMPAIGN='${RS_ILC20_DIR}' CONFIG=configs/ilc20.yaml LIDAR=0 TECHS=wifi \
    OUT='${PROJECT_BINARY_DIR}/regression/ilc20'")
set_tests_properties(pipeline.ilc20 PROPERTIES FIXTURES_SETUP run_ilc20 TIMEOUT 900
  SKIP_RETURN_CODE 77 ENVIRONMENT "MAKEFLAGS=;MAKELEVEL=;MFLAGS=")
rs_test(real_data_test SOURCES stages/real_data_test.cc DEPS rs_io
  PROPERTIES FIXTURES_REQUIRED run_ilc20)
