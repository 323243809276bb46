# libFuzzer targets of the readers (`make fuzz` configures a clang build with
# -DRADIOSLAM_FUZZ=ON and sanitizer flags). The committed seeds and crashers under corpus/
# are also replayed by fuzz_regression_test in every build.
rs_test(fuzz_regression_test SOURCES fuzz_regression_test.cc DEPS rs_io)
if(NOT RADIOSLAM_FUZZ)
  return()
endif()
foreach(target json ply carmen ilc20 radio_csv yaml)
  add_executable(fuzz_${target} fuzz_${target}.cc)
  target_link_libraries(fuzz_${target} PRIVATE rs_io)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
