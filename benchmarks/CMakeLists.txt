# Google Benchmark targets (`make bench` runs every bin/*_benchmark).

# Solve times of the standard 2D pose-graph benchmarks (../shared/datasets/posegraphs-2d).
add_executable(graph_benchmark graph_benchmark.cc)
target_link_libraries(graph_benchmark PRIVATE rs_graph benchmark::benchmark)
target_compile_definitions(graph_benchmark PRIVATE RS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Eq. 2 similarity of WiFi fingerprints (the paper: 0.029 ms with 44 MACs) and the
# inverted-index candidate search.
add_executable(similarity_benchmark similarity_benchmark.cc)
target_link_libraries(similarity_benchmark PRIVATE rs_radio benchmark::benchmark)
# The radio simulator's kernels: exact shadowing, its upper bound, the capped wall loss.
add_executable(sim_benchmark sim_benchmark.cc)
target_link_libraries(sim_benchmark PRIVATE rs_sim benchmark::benchmark)
target_compile_definitions(sim_benchmark PRIVATE RS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(RADIOSLAM_WITH_LIDAR AND TARGET rs_lidar)
  # Our point-to-line ICP against PCL's default ICP on the same 600-point scan pairs.
  add_executable(scan_match_benchmark scan_match_benchmark.cc)
  target_include_directories(scan_match_benchmark SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(scan_match_benchmark PRIVATE ${PCL_DEFINITIONS})
  # GCC 12 reports -Warray-bounds inside Eigen code inlined into PCL templates.
  target_compile_options(scan_match_benchmark PRIVATE -Wno-array-bounds)
  target_link_libraries(scan_match_benchmark PRIVATE rs_lidar benchmark::benchmark
                        ${PCL_LIBRARIES})
  # Branch-and-bound global loop search (pipeline/lidar/branch_bound.h).
  add_executable(global_search_benchmark global_search_benchmark.cc)
  target_link_libraries(global_search_benchmark PRIVATE rs_lidar benchmark::benchmark)
endif()
