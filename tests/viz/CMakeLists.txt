rs_test(viz_test SOURCES plot_test.cc png_test.cc DEPS rs_viz)
# scripts/report.py on a run written by the test; the headless-Chromium half skips (77) with a
# message when Chromium is not installed.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME report_page COMMAND ${Python3_EXECUTABLE}
           ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py ${PROJECT_SOURCE_DIR} --no-browser)
  add_test(NAME report_browser COMMAND ${Python3_EXECUTABLE}
           ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py ${PROJECT_SOURCE_DIR} --browser-only)
  set_tests_properties(report_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
