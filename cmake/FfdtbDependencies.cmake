# Finds every dependency once and records which modules can be built. Packages come from Debian 12
# (scripts/install_deps.sh); nothing is downloaded at build time.

set(FFDTB_MISSING "")
macro(ffdtb_require_or_note found what)
  if(NOT ${found})
    list(APPEND FFDTB_MISSING "${what}")
    if(FFDTB_REQUIRE_ALL)
      message(FATAL_ERROR "FFDTB_REQUIRE_ALL: ${what} not found (run scripts/install_deps.sh)")
    endif()
  endif()
endmacro()

# MuJoCo by path rather than Debian's mujocoConfig.cmake, which names a qhull include folder that
# only libqhull-dev creates. FFDTB_MUJOCO_ROOT points at an unpacked libmujoco-dev (the GPU box).
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h HINTS ${FFDTB_MUJOCO_ROOT}/usr/include)
find_library(MUJOCO_LIBRARY NAMES mujoco HINTS ${FFDTB_MUJOCO_ROOT}/usr/lib/x86_64-linux-gnu)
if(NOT MUJOCO_INCLUDE_DIR OR NOT MUJOCO_LIBRARY)
  message(FATAL_ERROR "MuJoCo not found: install libmujoco-dev (scripts/install_deps.sh)")
endif()
add_library(ffdtb_mujoco INTERFACE IMPORTED)
set_target_properties(ffdtb_mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${MUJOCO_INCLUDE_DIR}"
                                              INTERFACE_LINK_LIBRARIES "${MUJOCO_LIBRARY}")
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# Off-screen GL is loaded at run time (sim/gl_context_osmesa.cc says why): OSMesa needs nothing at
# build time, EGL needs only its headers (libegl-dev, or carried to the GPU box).
find_path(EGL_INCLUDE_DIR EGL/egl.h HINTS ${FFDTB_EGL_INCLUDE_DIR})
if(EGL_INCLUDE_DIR)
  set(FFDTB_HAVE_EGL ON)
endif()
ffdtb_require_or_note(FFDTB_HAVE_EGL "EGL headers (libegl-dev)")

find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 QUIET)
find_package(yaml-cpp QUIET)
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs videoio dnn)
find_package(Bullet QUIET)
find_package(Torch QUIET)
find_package(GTest QUIET)
find_package(benchmark QUIET)
ffdtb_require_or_note(CLI11_FOUND "CLI11 (libcli11-dev)")
ffdtb_require_or_note(nlohmann_json_FOUND "nlohmann_json (nlohmann-json3-dev)")
ffdtb_require_or_note(yaml-cpp_FOUND "yaml-cpp (libyaml-cpp-dev)")
ffdtb_require_or_note(OpenCV_FOUND "OpenCV (libopencv-dev)")
ffdtb_require_or_note(BULLET_FOUND "Bullet (libbullet-dev)")
ffdtb_require_or_note(Torch_FOUND "LibTorch (libtorch-dev)")
ffdtb_require_or_note(GTest_FOUND "GoogleTest (libgtest-dev)")

function(ffdtb_print_summary)
  message(STATUS "ffdtb: EGL=${FFDTB_HAVE_EGL} OpenCV=${OpenCV_FOUND} "
                 "Torch=${Torch_FOUND} Bullet=${BULLET_FOUND} GTest=${GTest_FOUND}")
  if(FFDTB_MISSING)
    message(STATUS "ffdtb: not found (modules needing them are skipped): ${FFDTB_MISSING}")
  endif()
endfunction()
