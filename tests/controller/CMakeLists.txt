# Controller suites. Unit tests use the controller alone; the closed-loop tests link ffd_sim to fly
# the vehicle in MuJoCo through eval/vehicle_io (the library itself never sees MuJoCo).
add_library(ffd_controller_test_support STATIC sim_harness.cc)
target_link_libraries(ffd_controller_test_support PUBLIC ffd_vehicle_io PRIVATE ffdtb_warnings)
target_include_directories(ffd_controller_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ffd_controller_test_support PRIVATE ffdtb_source_dir)

ffdtb_add_gtest(controller_unit_test
  SOURCES arm_kinematics_test.cc collision_world_test.cc rotor_allocation_test.cc trajectory_test.cc
          odometry_error_model_test.cc target_localisation_test.cc target_tracker_test.cc
          mission_test.cc outcome_test.cc
  LIBS ffd_controller
  LABELS unit)
ffdtb_add_gtest(controller_sim_test
  SOURCES vehicle_params_test.cc flight_sim_test.cc arm_sim_test.cc
  LIBS ffd_controller_test_support
  LABELS unit)
ffdtb_add_gtest(controller_pick_test
  SOURCES pick_sim_test.cc
  LIBS ffd_controller_test_support
  LABELS slow)

# controller/ sees only what a real vehicle sees: no MuJoCo, no sim/ (ARCHITECTURE.md).
ffdtb_add_include_boundary_test(controller_includes_neither_mujoco_nor_sim controller
  "mujoco|sim/|scenes/|eval/")
