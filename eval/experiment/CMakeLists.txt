# Scenarios, sweeps and the regression gate (issue 8), Slurm scripts and run outputs. Episodes come
# in through EpisodeFn (episode_record.h); this library never sees the runner.
if(NOT (TARGET ffd_scenes AND TARGET ffd_controller AND TARGET ffd_eval_effects
        AND yaml-cpp_FOUND))
  return()
endif()
add_library(ffd_eval_experiment STATIC
  episode_record.cc
  episode_summary.cc
  gate_datasets.cc
  output_paths.cc
  regress.cc
  results_log.cc
  run_identity.cc
  run_outputs.cc
  scenario.cc
  slurm.cc
  sweep.cc
  sweep_merge.cc
  sweep_metrics.cc
  sweep_plot.cc
)
target_include_directories(ffd_eval_experiment PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(ffd_eval_experiment PUBLIC FFDTB_HAVE_SCENARIOS
                                               PRIVATE FFDTB_VERSION="${PROJECT_VERSION}")
# controller/: its Outcome names and odometry error parameters; scenes/: scene specs, seeds and dataset presets.
target_link_libraries(ffd_eval_experiment PUBLIC ffd_eval_metrics ffd_eval_effects ffd_scenes
                                                 ffd_controller ffd_common yaml-cpp
                                          PRIVATE ffdtb_warnings)
if(TARGET ffd_detector)  # a scenario's detector name is checked against the registry
  target_compile_definitions(ffd_eval_experiment PUBLIC FFDTB_HAVE_DETECTORS)
  target_link_libraries(ffd_eval_experiment PUBLIC ffd_detector)
endif()
