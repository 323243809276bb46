rs_stage(parse DEPS rs_io rs_pdr rs_ros)
foreach(stage config simulate synthesize train radio_loops optimize radio_map lidar_odometry lidar_loops rasterize
              evaluate inject_outliers)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
