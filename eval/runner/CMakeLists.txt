# The episode runner (issue 7): the one place that joins sim + scenes + detector + controller.
# ffd_vehicle_io (the vehicle's parameters, sensors and actuators in MuJoCo) is also what the
# controller's sim tests use.
if(NOT TARGET ffd_controller)
  return()
endif()
add_library(ffd_vehicle_io STATIC vehicle_io.cc)
target_include_directories(ffd_vehicle_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ffd_vehicle_io PUBLIC ffd_controller ffd_sim PRIVATE ffdtb_warnings)

if(TARGET ffd_scenes AND TARGET ffd_detector AND TARGET ffd_eval_effects)
  add_library(ffd_eval_runner STATIC
    episode.cc
    episode_judge.cc
    episode_log.cc
    episode_setup.cc
    episode_video.cc
    grasp_trace.cc
    h264_writer.cc
    label_boxes.cc
  )
  target_include_directories(ffd_eval_runner PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_definitions(ffd_eval_runner PUBLIC FFDTB_HAVE_EPISODE)
  target_link_libraries(ffd_eval_runner PUBLIC ffd_vehicle_io ffd_detector ffd_scenes
                                               ffd_eval_metrics ffd_eval_effects nlohmann_json::nlohmann_json
                                        PRIVATE ffdtb_warnings)
endif()
