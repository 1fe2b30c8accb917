# Reports and the sensitivity analysis (issue 19), on fake episodes (fake_episode.cc: experiments'
# plumbing fixture); then the pages in headless Chromium: broken images, videos the browser cannot
# play, console errors or empty tables fail it.
if(TARGET ffd_eval_report)
  add_library(ffd_report_fixture STATIC report_fixture.cc ../experiment/fake_episode.cc)
  target_include_directories(ffd_report_fixture PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(ffd_report_fixture PUBLIC ffd_eval_report PRIVATE ffdtb_warnings)
  ffdtb_add_gtest(eval_report_test SOURCES report_test.cc LIBS ffd_report_fixture LABELS unit)
  add_executable(report_fixture report_fixture_main.cc)
  target_link_libraries(report_fixture PRIVATE ffd_report_fixture ffdtb_warnings)

  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND AND TARGET ffdtb)
    add_test(NAME eval_report_browser
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.py
                     $<TARGET_FILE:report_fixture> $<TARGET_FILE:ffdtb>
                     ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
    set_tests_properties(eval_report_browser PROPERTIES LABELS "render;browser" TIMEOUT 600
                                                        SKIP_RETURN_CODE 77)
  endif()
endif()
