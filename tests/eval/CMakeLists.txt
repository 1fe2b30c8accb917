ffdtb_add_gtest(eval_cli_test
  SOURCES cli_test.cc
  LIBS ffd_eval
  LABELS unit)
target_compile_definitions(eval_cli_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
add_dependencies(eval_cli_test ffdtb)

if(TARGET ffd_detector AND OpenCV_FOUND)
  ffdtb_add_gtest(eval_cli_coco_test
    SOURCES cli_coco_test.cc
    LIBS ffd_eval
    LABELS unit)
  target_compile_definitions(eval_cli_coco_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
  add_dependencies(eval_cli_coco_test ffdtb)
endif()

ffdtb_add_gtest(eval_metrics_test
  SOURCES coco_evaluator_test.cc coco_io_test.cc
  LIBS ffd_eval
  LABELS unit)

# COCOeval transliterated to plain Python (pycocotools is not installable here) against the tool.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND AND TARGET ffdtb)
  add_test(NAME eval_cocoeval_reference
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cocoeval_reference.py
                   $<TARGET_FILE:ffdtb> ${CMAKE_CURRENT_BINARY_DIR}/cocoeval_reference)
  set_tests_properties(eval_cocoeval_reference PROPERTIES LABELS unit TIMEOUT 300)
endif()

if(TARGET ffd_detector_core AND TARGET ffd_scenes)
  ffdtb_add_gtest(eval_packed_dataset_test
    SOURCES packed_dataset_test.cc
    LIBS ffd_eval ffd_detector_core nlohmann_json::nlohmann_json
    LABELS render)
  target_compile_definitions(eval_packed_dataset_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
  add_dependencies(eval_packed_dataset_test ffdtb)
endif()

# Episode runner (issue 7): setup pieces (fast), then whole episodes (rendering, a minute each).
if(TARGET ffd_vehicle_io AND TARGET ffd_scenes AND TARGET ffd_detector)
  ffdtb_add_gtest(eval_episode_setup_test
    SOURCES episode_setup_test.cc episode_video_test.cc
    LIBS ffd_eval
    LABELS unit)
  ffdtb_add_gtest(eval_episode_test
    SOURCES episode_test.cc
    LIBS ffd_eval
    LABELS render slow)
endif()

# Scenarios, sweeps and the regression gate (issue 8); fake_episode.cc is a plumbing fixture only.
if(TARGET ffd_eval AND TARGET ffd_controller AND OpenCV_FOUND)
  ffdtb_add_gtest(eval_scenario_test
    SOURCES scenario_test.cc sensor_effects_test.cc wind_test.cc stats_test.cc sweep_test.cc
            regress_test.cc run_outputs_test.cc fake_episode.cc
    LIBS ffd_eval
    LABELS unit)
  ffdtb_add_gtest(eval_detector_sweep_test SOURCES detector_sweep_test.cc LIBS ffd_eval LABELS unit)
  ffdtb_add_gtest(eval_cli_scenario_test SOURCES cli_scenario_test.cc LABELS unit)
  target_compile_definitions(eval_cli_scenario_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
  add_dependencies(eval_cli_scenario_test ffdtb)
  if(TARGET ffd_vehicle_io AND TARGET ffd_detector)
    ffdtb_add_gtest(eval_episode_scenario_test
      SOURCES episode_scenario_test.cc
      LIBS ffd_eval
      LABELS render slow)
    target_compile_definitions(eval_episode_scenario_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
    add_dependencies(eval_episode_scenario_test ffdtb)
  endif()
endif()

# Detector-only sweeps rendered for real through the tool (issue 8): a few seconds of OSMesa.
if(TARGET ffd_eval AND TARGET ffd_detector AND TARGET ffd_controller AND OpenCV_FOUND)
  ffdtb_add_gtest(eval_cli_detector_sweep_test SOURCES cli_detector_sweep_test.cc LABELS render)
  target_compile_definitions(eval_cli_detector_sweep_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
  add_dependencies(eval_cli_detector_sweep_test ffdtb)
endif()

# Reports and the sensitivity analysis (issue 19), on fake episodes; then the pages in headless
# Chromium: broken images, videos the browser cannot play, console errors or empty tables fail it.
if(TARGET ffd_report)
  add_library(ffd_report_fixture STATIC report_fixture.cc fake_episode.cc)
  target_link_libraries(ffd_report_fixture PUBLIC ffd_report PRIVATE ffdtb_warnings)
  ffdtb_add_gtest(eval_report_test SOURCES report_test.cc LIBS ffd_report_fixture LABELS unit)
  add_executable(report_fixture report_fixture_main.cc)
  target_link_libraries(report_fixture PRIVATE ffd_report_fixture ffdtb_warnings)
  if(Python3_Interpreter_FOUND)
    add_test(NAME eval_report_browser
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.py
                     $<TARGET_FILE:report_fixture> $<TARGET_FILE:ffdtb>
                     ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
    set_tests_properties(eval_report_browser PROPERTIES LABELS "render;browser" TIMEOUT 600
                                                        SKIP_RETURN_CODE 77)
  endif()
endif()
