add_library(ffd_sim
  gl_context.cc
  gl_context_osmesa.cc
  mujoco_errors.cc
  renderer.cc
  vehicle.cc
  world_model.cc
  world_state.cc
)
target_include_directories(ffd_sim PUBLIC ${PROJECT_SOURCE_DIR})
# GL libraries are loaded at run time (see gl_context_osmesa.cc); only EGL's headers are needed.
target_link_libraries(ffd_sim PUBLIC ffdtb_mujoco Eigen3::Eigen PRIVATE ${CMAKE_DL_LIBS} ffdtb_warnings)
target_compile_definitions(ffd_sim PUBLIC FFDTB_HAVE_OSMESA)
if(FFDTB_HAVE_EGL)
  target_sources(ffd_sim PRIVATE gl_context_egl.cc)
  target_compile_definitions(ffd_sim PUBLIC FFDTB_HAVE_EGL)
  target_include_directories(ffd_sim SYSTEM PRIVATE ${EGL_INCLUDE_DIR})
endif()
