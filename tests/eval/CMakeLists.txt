# eval/'s suites, one folder per library (mirroring eval/), and the include boundaries between them.
foreach(part metrics effects runner experiment report tool)
  add_subdirectory(${part})
endforeach()

# The rows of ARCHITECTURE.md's table for eval/'s libraries: each sees only those below it, and
# experiments never see the runner (they drive episodes through EpisodeFn); reports read what
# experiments write and see neither the runner nor the tool.
ffdtb_add_include_boundary_test(eval_metrics_includes_only_the_base eval/metrics
  "eval/(effects|runner|experiment|report|tool)/|sim/|scenes/|detector/|controller/|mujoco")
ffdtb_add_include_boundary_test(eval_effects_includes_neither_runner_nor_experiment eval/effects
  "eval/(runner|experiment|report|tool)/|detector/|controller/")
ffdtb_add_include_boundary_test(eval_runner_includes_no_experiment eval/runner
  "eval/(experiment|report|tool)/")
ffdtb_add_include_boundary_test(eval_experiment_includes_no_runner eval/experiment
  "eval/(runner|report|tool)/")
ffdtb_add_include_boundary_test(eval_report_includes_neither_runner_nor_tool eval/report
  "eval/(runner|tool)/|sim/|detector/|controller/|mujoco")
# The runner wires MuJoCo through sim/ (Forward, SetBodyForce, CameraVelocity, FindAttachments):
# no mj_ function is called anywhere in eval/ (reading mjData through WorldState is allowed).
add_test(NAME eval_makes_no_mujoco_call
         COMMAND sh -c "! grep -rnE '(^|[^.>_[:alnum:]])mj_[[:alnum:]_]+\\(' '${PROJECT_SOURCE_DIR}/eval'")
set_tests_properties(eval_makes_no_mujoco_call PROPERTIES LABELS unit)
