rs_library(rs_graph
  SOURCES pose_graph.cc graph_builder.cc g2o.cc optimize.cc
  DEPS rs_io Ceres::ceres)

# Google Benchmark: solve times of the 2D pose-graph benchmarks (bin/graph_benchmark).
add_executable(graph_benchmark g2o_benchmark.cc)
target_link_libraries(graph_benchmark PRIVATE rs_graph benchmark::benchmark)
target_compile_definitions(graph_benchmark PRIVATE RS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
