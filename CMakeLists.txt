cmake_minimum_required(VERSION 3.18)
# C is needed by MPI, which Debian 12's VTK (pulled in by PCL's config) requires.
project(radioslam VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The LiDAR library (pipeline/lidar) uses no PCL. OFF drops the LiDAR sections from the config
# registry, the LiDAR end-to-end tests and the ICP-against-PCL benchmark, the only PCL user.
option(RADIOSLAM_WITH_LIDAR "LiDAR config sections, end-to-end tests and the PCL benchmark" ON)
option(RADIOSLAM_FUZZ "Build the libFuzzer targets of the readers (clang; make fuzz)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Ceres REQUIRED)
# OpenCV: only core and imgproc (drawing) are used; PNGs are written with zlib
# (pipeline/viz/png.h), not imgcodecs, whose Debian build loads GDAL and its dependencies. Debian
# ships the CMake config only in the full libopencv-dev, so fall back to the per-module -dev
# packages' headers and libraries.
find_package(OpenCV QUIET COMPONENTS core imgproc)
add_library(rs_opencv INTERFACE)
if(OpenCV_FOUND)
  target_link_libraries(rs_opencv INTERFACE ${OpenCV_LIBS})
  target_include_directories(rs_opencv INTERFACE ${OpenCV_INCLUDE_DIRS})
else()
  find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  foreach(module core imgproc)
    find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
    target_link_libraries(rs_opencv INTERFACE ${OPENCV_${module}_LIBRARY})
  endforeach()
  target_include_directories(rs_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
endif()
if(RADIOSLAM_WITH_LIDAR)
  # PCL, for benchmarks/scan_match_benchmark only. Debian 12: PCL's config loads VTK, whose
  # targets need MPI::MPI_C.
  find_package(MPI COMPONENTS C)
  find_package(PCL REQUIRED COMPONENTS common kdtree search registration)
endif()
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

# rs_library(NAME SOURCES ... DEPS ...): a static library under pipeline/.
function(rs_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
endfunction()

# rs_stage(NAME DEPS ...): the executable rs-NAME from stages/NAME/main.cpp.
function(rs_stage name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  string(REPLACE "_" "-" exe "rs-${name}")
  add_executable(${exe} ${PROJECT_SOURCE_DIR}/stages/${name}/main.cpp)
  target_link_libraries(${exe} PRIVATE rs_app ${ARG_DEPS})
endfunction()

add_subdirectory(pipeline)
add_subdirectory(stages)

include(CTest)
if(BUILD_TESTING)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
add_subdirectory(benchmarks)
