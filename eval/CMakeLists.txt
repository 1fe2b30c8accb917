# eval/: metrics, episode runner, scenarios, and the ffdtb tool (the only place that wires every
# module together). Parts needing packages that are absent are left out, so the renderer benchmark
# still builds on a bare GPU machine.
add_library(ffd_eval
  bench_metrics.cc
  cli.cc
  cli_bench.cc
  cli_eval_detections.cc
  coco_evaluator.cc
  coco_io.cc
  coco_params.cc
  coco_summary.cc
  detection_types.cc
  duplicate_rate.cc
  machine_info.cc
  pr_curves.cc
)
target_include_directories(ffd_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(ffd_eval PRIVATE FFDTB_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(ffd_eval PRIVATE ffdtb_source_dir)
target_link_libraries(ffd_eval PUBLIC ffd_sim CLI11::CLI11 nlohmann_json::nlohmann_json PRIVATE ffdtb_warnings)
if(OpenCV_FOUND)
  target_sources(ffd_eval PRIVATE cli_render.cc image_io.cc)
  target_compile_definitions(ffd_eval PUBLIC FFDTB_HAVE_OPENCV)
  target_include_directories(ffd_eval SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(ffd_eval PUBLIC ${OpenCV_LIBS})
endif()

if(TARGET ffd_scenes)
  target_sources(ffd_eval PRIVATE scene_arg.cc cli_scene.cc cli_render_dataset.cc label_boxes.cc
                                  packed_dataset.cc)
  target_compile_definitions(ffd_eval PUBLIC FFDTB_HAVE_SCENES)
  target_link_libraries(ffd_eval PUBLIC ffd_scenes)
  if(OpenCV_FOUND)
    # Camera and wind effects: scenarios set them, the episode runner applies them.
    target_sources(ffd_eval PRIVATE cli_dataset_stats.cc sensor_effects.cc wind.cc)
  endif()
endif()

# FFD training commands (LibTorch stays inside detector/'s translation units).
if(TARGET ffd_detector_core)
  target_sources(ffd_eval PRIVATE cli_train.cc)
  target_compile_definitions(ffd_eval PUBLIC FFDTB_HAVE_DETECTOR)
  target_link_libraries(ffd_eval PUBLIC ffd_detector_core)
endif()

# The Detector registry (ffd_detector: LibTorch and OpenCV dnn): detectors over datasets, ONNX
# export and the detector benchmark.
if(TARGET ffd_detector AND OpenCV_FOUND)
  target_sources(ffd_eval PRIVATE bench_detector.cc cli_coco_fit.cc cli_detect.cc dataset_detect.cc cli_export_onnx.cc)
  target_compile_definitions(ffd_eval PUBLIC FFDTB_HAVE_DETECTORS)
  target_link_libraries(ffd_eval PUBLIC ffd_detector)
endif()

# Scenarios, sweeps and the regression gate (issue 8).
if(TARGET ffd_scenes AND TARGET ffd_controller AND OpenCV_FOUND AND yaml-cpp_FOUND)
  target_sources(ffd_eval PRIVATE
    cli_check.cc cli_regress.cc cli_run.cc cli_sweep.cc config_fields.cc episode_adapter.cc
    episode_record.cc episode_summary.cc gate_datasets.cc output_paths.cc regress.cc results_log.cc run_outputs.cc
    scenario.cc slurm.cc stats.cc sweep.cc sweep_merge.cc sweep_metrics.cc sweep_plot.cc
    world_effects.cc)
  target_compile_definitions(ffd_eval PUBLIC FFDTB_HAVE_SCENARIOS
                                      PRIVATE FFDTB_VERSION="${PROJECT_VERSION}")
  target_link_libraries(ffd_eval PUBLIC ffd_controller yaml-cpp)
  add_subdirectory(report)
  target_compile_definitions(ffd_eval PUBLIC FFDTB_HAVE_REPORT)
  target_link_libraries(ffd_eval PUBLIC ffd_report)
endif()

add_executable(ffdtb ffdtb_main.cc)
target_link_libraries(ffdtb PRIVATE ffd_eval ffdtb_warnings)
set_target_properties(ffdtb PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Episode runner (issue 7): the one place that joins sim + scenes + detector + controller.
# ffd_vehicle_io (the vehicle's parameters, sensors and actuators in MuJoCo) is also what the
# controller's sim tests use.
if(TARGET ffd_controller)
  add_library(ffd_vehicle_io STATIC vehicle_io.cc)
  target_include_directories(ffd_vehicle_io PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(ffd_vehicle_io PUBLIC ffd_controller ffd_sim PRIVATE ffdtb_warnings)
  if(TARGET ffd_scenes AND TARGET ffd_detector AND OpenCV_FOUND)
    target_sources(ffd_eval PRIVATE cli_episode.cc episode.cc episode_judge.cc episode_log.cc
                                    episode_setup.cc episode_video.cc h264_writer.cc)
    target_compile_definitions(ffd_eval PUBLIC FFDTB_HAVE_EPISODE)
    target_link_libraries(ffd_eval PUBLIC ffd_vehicle_io ffd_detector)
  endif()
  # Detector-only sweeps (issue 8): rendered evaluation sets through the detector registry.
  if(TARGET ffd_scenes AND TARGET ffd_detector AND OpenCV_FOUND AND yaml-cpp_FOUND)
    target_sources(ffd_eval PRIVATE detector_sweep.cc)
  endif()
endif()
