ffdtb_add_gtest(sim_unit_test
  SOURCES breakable_weld_test.cc vehicle_test.cc world_test.cc
  LIBS ffd_sim
  LABELS unit)
ffdtb_add_gtest(sim_render_test
  SOURCES renderer_test.cc
  LIBS ffd_sim
  LABELS render)
