# The house test: the link graph of the pipeline libraries (rs_*) and of the stage
# executables, as CMake resolved it, written at configure time to link_graph.txt, then
# checked by layers_test.py against the layer table of docs/architecture.md and against the
# #include lines of pipeline/ and stages/ (a file includes only its own library's headers or
# those of libraries its library links).
set(rs_graph_lines "")
function(rs_collect_targets dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    if(NOT type MATCHES "STATIC_LIBRARY|EXECUTABLE" OR NOT t MATCHES "^rs[-_]")
      continue()
    endif()
    get_target_property(src_dir ${t} SOURCE_DIR)
    get_target_property(sources ${t} SOURCES)
    get_target_property(links ${t} LINK_LIBRARIES)
    if(NOT links)
      set(links "")
    endif()
    set(abs_sources "")
    foreach(s ${sources})
      get_filename_component(a ${s} ABSOLUTE BASE_DIR ${src_dir})
      file(RELATIVE_PATH r ${PROJECT_SOURCE_DIR} ${a})
      list(APPEND abs_sources ${r})
    endforeach()
    string(REPLACE ";" " " abs_sources "${abs_sources}")
    string(REPLACE ";" " " links "${links}")
    set(rs_graph_lines "${rs_graph_lines}${t}|${type}|${abs_sources}|${links}\n")
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d ${subdirs})
    rs_collect_targets(${d})  # Appends to rs_graph_lines here.
  endforeach()
  set(rs_graph_lines "${rs_graph_lines}" PARENT_SCOPE)
endfunction()
rs_collect_targets(${PROJECT_SOURCE_DIR}/pipeline)
rs_collect_targets(${PROJECT_SOURCE_DIR}/stages)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/link_graph.txt
  "# target|type|sources|direct link libraries (written by tests/arch/CMakeLists.txt)\n"
  "${rs_graph_lines}")

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture.layers
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.py
    --graph ${CMAKE_CURRENT_BINARY_DIR}/link_graph.txt
    --doc ${PROJECT_SOURCE_DIR}/docs/architecture.md --root ${PROJECT_SOURCE_DIR})
