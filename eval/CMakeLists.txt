# eval/: one library per subfolder (ARCHITECTURE.md's module table), lowest first:
#   metrics     COCO AP, PR curves, statistics                      (base only)
#   effects     sensor and world effects, wind, image files          (base, OpenCV, scenes' types)
#   runner      the episode: the one place that wires sim + scenes + detector + controller
#   experiment  scenarios, sweeps, the gate, Slurm, run outputs      (never the runner)
#   report      report.html of runs, sweeps and the gate; sensitivity (reads experiments' outputs)
#   tool        the ffdtb command, its benchmarks and the adapters that join runner and experiment
# Parts needing packages that are absent are left out, so the renderer benchmark still builds on a
# bare GPU machine.
foreach(part metrics effects runner experiment report tool)
  add_subdirectory(${part})
endforeach()
