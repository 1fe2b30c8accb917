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
  ffdtb_add_gtest(eval_cli_detector_sweep_test SOURCES cli_detector_sweep_test.cc LABELS render)
  target_compile_definitions(eval_cli_detector_sweep_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
  add_dependencies(eval_cli_detector_sweep_test ffdtb)
endif()
