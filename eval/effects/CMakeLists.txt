# What lies between the world and the sensors: camera effects, wind, world effects on the scene
# spec, and image files (OpenCV). Scenarios set them; the runner applies them.
if(NOT OpenCV_FOUND)
  return()
endif()
add_library(ffd_eval_effects STATIC image_io.cc)
target_include_directories(ffd_eval_effects PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(ffd_eval_effects SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ffd_eval_effects PUBLIC ffd_common ffd_sim ${OpenCV_LIBS}
                                       PRIVATE ffdtb_warnings)
if(TARGET ffd_scenes)
  target_sources(ffd_eval_effects PRIVATE calibration_error.cc detection_latency.cc imu_model.cc
                                          rotor_model.cc sensor_effects.cc stereo_depth.cc wind.cc
                                          world_effects.cc)
  target_compile_definitions(ffd_eval_effects PUBLIC FFDTB_HAVE_EFFECTS)
  target_link_libraries(ffd_eval_effects PUBLIC ffd_scenes)
endif()
