# Layers, bottom-up (docs/architecture.md, checked by the test architecture.layers):
# core -> io -> sim / pdr / ros / radio / lidar -> graph -> viz -> map / eval -> app.
rs_library(rs_core
  SOURCES core/se2.cc core/types.cc core/trajectory.cc core/error.cc core/sha256.cc
          core/progress.cc core/align.cc
  DEPS Eigen3::Eigen)

find_package(ZLIB REQUIRED)  # CARMEN logs are gzip-compressed.
rs_library(rs_io
  SOURCES io/config.cc io/strict_yaml.cc io/atomic_file.cc io/provenance.cc io/json_util.cc io/trajectory_io.cc
          io/radio_io.cc io/constraints_io.cc io/scan_io.cc io/campaign.cc io/parse.cc
          io/carmen.cc io/ilc20.cc io/radio_csv.cc io/map_server.cc
  DEPS rs_core yaml-cpp nlohmann_json::nlohmann_json ZLIB::ZLIB)

rs_library(rs_app SOURCES app/stage.cc DEPS rs_io)

foreach(layer viz pdr ros sim radio lidar graph map eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# All stages' options by section (top layer: may depend on every library).
set(RS_REGISTRY_DEPS rs_app rs_sim rs_pdr rs_radio rs_graph rs_eval)
if(RADIOSLAM_WITH_LIDAR)
  list(APPEND RS_REGISTRY_DEPS rs_lidar rs_map)
endif()
rs_library(rs_registry SOURCES app/registry.cc DEPS ${RS_REGISTRY_DEPS})
if(RADIOSLAM_WITH_LIDAR)
  target_compile_definitions(rs_registry PRIVATE RS_WITH_LIDAR)
endif()
