# The ffdtb command, mostly run as a subprocess (FFDTB_BIN), and the adapters of eval/tool.
ffdtb_add_gtest(eval_cli_test
  SOURCES cli_test.cc
  LIBS ffd_eval_tool
  LABELS unit)
target_compile_definitions(eval_cli_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
add_dependencies(eval_cli_test ffdtb)

# Any COCO folder (JPEG photos of another size) through coco-fit, detect and eval-detections.
if(TARGET ffd_detector AND OpenCV_FOUND)
  ffdtb_add_gtest(eval_cli_coco_test SOURCES cli_coco_test.cc LIBS ffd_eval_tool LABELS unit)
  target_compile_definitions(eval_cli_coco_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
  add_dependencies(eval_cli_coco_test ffdtb)
endif()

if(TARGET ffd_detector_core AND TARGET ffd_scenes)
  ffdtb_add_gtest(eval_packed_dataset_test
    SOURCES packed_dataset_test.cc
    LIBS ffd_eval_tool ffd_detector_core nlohmann_json::nlohmann_json
    LABELS render)
  target_compile_definitions(eval_packed_dataset_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
  add_dependencies(eval_packed_dataset_test ffdtb)
  # render-dataset's path safety: it never deletes outside its own scratch folder.
  ffdtb_add_gtest(eval_render_dataset_test SOURCES render_dataset_test.cc LABELS render)
  target_compile_definitions(eval_render_dataset_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
  add_dependencies(eval_render_dataset_test ffdtb)
endif()

if(TARGET ffd_eval_experiment)
  ffdtb_add_gtest(eval_cli_scenario_test SOURCES cli_scenario_test.cc LABELS unit)
  target_compile_definitions(eval_cli_scenario_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
  add_dependencies(eval_cli_scenario_test ffdtb)
endif()

# Scenario episodes through the runner, and detector-only sweeps rendered for real (a few
# seconds of OSMesa).
if(TARGET ffd_eval_experiment AND TARGET ffd_eval_runner)
  ffdtb_add_gtest(eval_detector_sweep_test SOURCES detector_sweep_test.cc LIBS ffd_eval_tool
                  LABELS unit)
  ffdtb_add_gtest(eval_episode_scenario_test
    SOURCES episode_scenario_test.cc
    LIBS ffd_eval_tool
    LABELS render slow)
  target_compile_definitions(eval_episode_scenario_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
  add_dependencies(eval_episode_scenario_test ffdtb)
  # SIGKILL at random moments, resume, compare with an uninterrupted run (run and sweep).
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME eval_kill_test
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/kill_test.py
                     $<TARGET_FILE:ffdtb> ${CMAKE_CURRENT_BINARY_DIR}/kill_test 5)
    set_tests_properties(eval_kill_test PROPERTIES LABELS "render;slow" TIMEOUT 900)
  endif()
  ffdtb_add_gtest(eval_cli_detector_sweep_test SOURCES cli_detector_sweep_test.cc LABELS render)
  target_compile_definitions(eval_cli_detector_sweep_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
  add_dependencies(eval_cli_detector_sweep_test ffdtb)
endif()
