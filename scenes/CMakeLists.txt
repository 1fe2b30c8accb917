# scenes/: typed scene specs, the orchard and vertical-farm generators (MJCF + procedural textures +
# SceneInfo), ground-truth labels from segmentation renders, and dataset logic (viewpoints, COCO).
# Depends on sim/ only (no OpenCV, LibTorch, Bullet, detector/ or controller/).
if(NOT yaml-cpp_FOUND OR NOT nlohmann_json_FOUND)
  return()
endif()
add_library(ffd_scenes
  coco.cc
  dataset.cc
  farm.cc
  label.cc
  mesh_builder.cc
  mjcf_writer.cc
  orchard.cc
  registry.cc
  scene_spec.cc
  seeds.cc
  textures.cc
  viewpoints.cc
)
target_include_directories(ffd_scenes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ffd_scenes PUBLIC ffd_common ffd_sim Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE yaml-cpp
                                        ffdtb_warnings)
