# COCO-style detection metrics: evaluator, parameters, file I/O, summaries, PR curves, statistics.
add_library(ffd_eval_metrics STATIC
  coco_evaluator.cc
  coco_io.cc
  coco_params.cc
  coco_summary.cc
  detection_types.cc
  duplicate_rate.cc
  pr_curves.cc
  stats.cc
)
if(NOT FFD_REPO_ROOT)  # also built from detector/'s standalone project (the GPU machine)
  set(FFD_REPO_ROOT ${PROJECT_SOURCE_DIR})
endif()
target_include_directories(ffd_eval_metrics PUBLIC ${FFD_REPO_ROOT})
target_link_libraries(ffd_eval_metrics PUBLIC ffd_common nlohmann_json::nlohmann_json
                                       PRIVATE ffdtb_warnings)
if(OpenCV_FOUND)  # PR curve plots
  target_compile_definitions(ffd_eval_metrics PUBLIC FFDTB_HAVE_OPENCV)
  target_include_directories(ffd_eval_metrics SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(ffd_eval_metrics PUBLIC ${OpenCV_LIBS})
endif()
