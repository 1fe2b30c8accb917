# Scenarios, sweeps and the regression gate (issue 8); fake_episode.cc is a plumbing fixture only:
# experiments get their episodes through EpisodeFn and never link the runner.
if(TARGET ffd_eval_experiment)
  ffdtb_add_gtest(eval_scenario_test
    SOURCES scenario_test.cc sweep_test.cc regress_test.cc run_outputs_test.cc fake_episode.cc
    LIBS ffd_eval_experiment
    LABELS unit)
endif()
