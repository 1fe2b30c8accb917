# The ffdtb command: one subcommand per cli_<name>.cc, benchmarks per bench_<name>.cc, and the
# adapters that join the runner to experiments (episode_adapter, detector_sweep). Each part is
# built when the libraries it needs are.
add_library(ffd_eval_tool STATIC
  bench_metrics.cc
  cli.cc
  cli_bench.cc
  cli_eval_detections.cc
  interrupt.cc
)
target_include_directories(ffd_eval_tool PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ffd_eval_tool PUBLIC ffd_eval_metrics ffd_common ffd_sim CLI11::CLI11
                                           nlohmann_json::nlohmann_json PRIVATE ffdtb_warnings)
if(TARGET ffd_eval_effects)
  target_sources(ffd_eval_tool PRIVATE cli_render.cc)
  target_link_libraries(ffd_eval_tool PUBLIC ffd_eval_effects)
endif()

if(TARGET ffd_scenes)
  target_sources(ffd_eval_tool PRIVATE scene_arg.cc cli_scene.cc cli_render_dataset.cc
                                       packed_dataset.cc)
  target_compile_definitions(ffd_eval_tool PUBLIC FFDTB_HAVE_SCENES)
  target_link_libraries(ffd_eval_tool PUBLIC ffd_scenes)
  if(TARGET ffd_eval_effects)
    target_sources(ffd_eval_tool PRIVATE cli_dataset_stats.cc)
  endif()
endif()

# FFD training commands (LibTorch stays inside detector/'s translation units).
if(TARGET ffd_detector_core)
  target_sources(ffd_eval_tool PRIVATE cli_train.cc)
  target_compile_definitions(ffd_eval_tool PUBLIC FFDTB_HAVE_DETECTOR)
  target_link_libraries(ffd_eval_tool PUBLIC ffd_detector_core)
endif()

# The Detector registry (ffd_detector: LibTorch and OpenCV dnn): detectors over datasets, ONNX
# export and the detector benchmark.
if(TARGET ffd_detector AND OpenCV_FOUND)
  target_sources(ffd_eval_tool PRIVATE bench_detector.cc cli_coco_fit.cc cli_detect.cc cli_export_onnx.cc
                                       dataset_detect.cc)
  target_compile_definitions(ffd_eval_tool PUBLIC FFDTB_HAVE_DETECTORS)
  target_link_libraries(ffd_eval_tool PUBLIC ffd_detector)
endif()

if(TARGET ffd_eval_runner)
  target_sources(ffd_eval_tool PRIVATE bench_episode.cc cli_episode.cc)
  target_link_libraries(ffd_eval_tool PUBLIC ffd_eval_runner)
endif()

if(TARGET ffd_eval_experiment)
  # run, sweep and regress end by writing report.html (eval/report), whose commands are here too.
  target_sources(ffd_eval_tool PRIVATE cli_check.cc cli_regress.cc cli_report.cc cli_run.cc
                                       cli_sweep.cc)
  target_link_libraries(ffd_eval_tool PUBLIC ffd_eval_experiment ffd_eval_report)
  if(TARGET ffd_eval_runner)
    # Scenarios' episodes through the runner, and detector-only sweeps rendered for real.
    target_sources(ffd_eval_tool PRIVATE episode_adapter.cc detector_sweep.cc)
  endif()
endif()

add_executable(ffdtb ffdtb_main.cc)
target_link_libraries(ffdtb PRIVATE ffd_eval_tool ffdtb_warnings)
set_target_properties(ffdtb PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
