# HTML reports of runs, sweeps and the gate, and the sensitivity analysis (issue 19): a library of
# its own under the tool. ffd_eval's run, sweep and regress commands call it (and it reads their
# outputs through ffd_eval), so the two static libraries name each other until the commands move
# into a tool library of their own.
add_library(ffd_report STATIC
  cli_report.cc
  html.cc
  report.cc
  run_report.cc
  sensitivity.cc
  sweep_report.cc
)
target_link_libraries(ffd_report PUBLIC ffd_eval PRIVATE ffdtb_warnings)
