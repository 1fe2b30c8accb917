ffdtb_add_gtest(sim_unit_test
  SOURCES breakable_weld_test.cc vehicle_test.cc world_test.cc
  LIBS ffd_sim
  LABELS unit)
ffdtb_add_gtest(sim_render_test
  SOURCES renderer_test.cc
  LIBS ffd_sim
  LABELS render)

# sim/ knows MuJoCo, GL and Eigen only: no OpenCV, LibTorch, Bullet and nothing of the modules
# above it (ARCHITECTURE.md).
ffdtb_add_include_boundary_test(sim_includes_only_mujoco_gl_eigen sim
  "opencv2|torch/|btBullet|bullet/|scenes/|detector/|controller/|eval/")
