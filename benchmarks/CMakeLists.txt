# Benchmarks are added by the layers that need them.
if(RADIOSLAM_WITH_LIDAR AND TARGET rs_lidar)
  # Our point-to-line ICP against PCL's default ICP on the same 600-point scan pairs.
  add_executable(scan_match_benchmark scan_match_benchmark.cc)
  target_include_directories(scan_match_benchmark SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(scan_match_benchmark PRIVATE ${PCL_DEFINITIONS})
  # GCC 12 reports -Warray-bounds inside Eigen code inlined into PCL templates.
  target_compile_options(scan_match_benchmark PRIVATE -Wno-array-bounds)
  target_link_libraries(scan_match_benchmark PRIVATE rs_lidar benchmark::benchmark
                        ${PCL_LIBRARIES})
endif()
