# eval/'s suites, one folder per library (mirroring eval/), and the include boundaries between them.
foreach(part metrics effects runner experiment tool)
  add_subdirectory(${part})
endforeach()

# The rows of ARCHITECTURE.md's table for eval/'s libraries: each sees only those below it, and
# experiments never see the runner (they drive episodes through EpisodeFn).
ffdtb_add_include_boundary_test(eval_metrics_includes_only_the_base eval/metrics
  "eval/(effects|runner|experiment|tool)/|sim/|scenes/|detector/|controller/|mujoco")
ffdtb_add_include_boundary_test(eval_effects_includes_neither_runner_nor_experiment eval/effects
  "eval/(runner|experiment|tool)/|detector/|controller/")
ffdtb_add_include_boundary_test(eval_runner_includes_no_experiment eval/runner
  "eval/(experiment|tool)/")
ffdtb_add_include_boundary_test(eval_experiment_includes_no_runner eval/experiment
  "eval/(runner|tool)/")
