# HTML reports of runs, sweeps and the gate, and the sensitivity analysis (issue 19). Reads what
# experiments write (episode records, results logs, sweep tables, the gate's verdict) through
# eval/experiment and eval/metrics; never the runner or the tool, which calls it at the end of
# `run`, `sweep` and `regress` and holds its `report` and `sensitivity` commands.
if(NOT TARGET ffd_eval_experiment)
  return()
endif()
add_library(ffd_eval_report STATIC
  failure_chain.cc
  html.cc
  report.cc
  run_report.cc
  sensitivity.cc
  sweep_report.cc
)
target_include_directories(ffd_eval_report PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(ffd_eval_report PUBLIC FFDTB_HAVE_REPORT)
target_link_libraries(ffd_eval_report PUBLIC ffd_eval_experiment ffd_eval_metrics ffd_common
                                             nlohmann_json::nlohmann_json
                                      PRIVATE Eigen3::Eigen ffdtb_warnings)
