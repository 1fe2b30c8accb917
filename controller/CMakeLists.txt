# The controller under test: flight control, arm kinematics, perception to targets, planning and
# the mission. It sees only what a real vehicle sees, so it depends on Eigen and Bullet alone
# (never MuJoCo, sim/ or ground truth; ARCHITECTURE.md).
if(NOT BULLET_FOUND)
  return()
endif()

add_library(ffd_controller
  arm_kinematics.cc
  centre_of_mass.cc
  collision_world.cc
  controller.cc
  flight_controller.cc
  mission.cc
  odometry_error_model.cc
  outcome.cc
  rotor_allocation.cc
  scan_pattern.cc
  static_obstacle.cc
  target_localisation.cc
  target_tracker.cc
  trajectory.cc
)
target_include_directories(ffd_controller PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(ffd_controller SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS})
target_link_libraries(ffd_controller PUBLIC Eigen3::Eigen ${BULLET_LIBRARIES} PRIVATE ffdtb_warnings)
