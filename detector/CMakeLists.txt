# FFD detector. `ffd_detector_core` needs only LibTorch and builds standalone on the GPU machine:
#   cmake -S detector -B build-det -G Ninja -DCMAKE_PREFIX_PATH=<libtorch> && ninja -C build-det
# Same sources against Debian's LibTorch 1.13 (CPU) and LibTorch 2.x (CUDA).
cmake_minimum_required(VERSION 3.18)
if(NOT PROJECT_NAME)
  project(ffd_detector_standalone LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
  endif()
  find_program(CCACHE_PROGRAM ccache)
  if(CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  endif()
  add_library(ffdtb_warnings INTERFACE)
  # The top level's flags, so ccache serves both builds.
  target_compile_options(ffdtb_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                                  -Wcast-align -Wunused -Woverloaded-virtual)
  find_package(Torch REQUIRED)
  # The safetensors format in common/ (header-only; carried to the GPU machine in .devdeps).
  find_package(nlohmann_json 3 REQUIRED)
  find_package(CLI11 CONFIG REQUIRED)  # ffd_train's command line (header-only, also carried)
  # The base's YAML field visitor reads the configs (its .deb is carried; LD_LIBRARY_PATH finds it).
  find_package(yaml-cpp REQUIRED)
  set(FFD_DETECTOR_STANDALONE ON)
  # Sources include "detector/..." relative to the repository root.
  get_filename_component(FFD_REPO_ROOT ${CMAKE_CURRENT_SOURCE_DIR} DIRECTORY)
else()
  set(FFD_REPO_ROOT ${PROJECT_SOURCE_DIR})
endif()

if(NOT Torch_FOUND)
  message(STATUS "detector: LibTorch not found, skipping ffd_detector")
  return()
endif()
if(FFDTB_FUZZ)
  message(STATUS "detector: fuzz build, skipping ffd_detector (fuzz/ compiles its readers)")
  return()
endif()
if(FFD_DETECTOR_STANDALONE)  # the base (atomic writes, ParallelFor, safetensors), COCO AP
  add_subdirectory(${FFD_REPO_ROOT}/common ${CMAKE_BINARY_DIR}/common)
  add_subdirectory(${FFD_REPO_ROOT}/eval/metrics ${CMAKE_BINARY_DIR}/eval_metrics)
endif()

# Torch-free pieces (config, codec, assignment) and the LibTorch pieces in few, cohesive
# translation units (each LibTorch TU costs ~20 s to compile here).
add_library(ffd_detector_core STATIC
  assignment.cc
  augment.cc
  box_codec.cc
  config.cc
  model.cc
  matcher.cc
  onnx_export.cc
  onnx_proto.cc
  safetensors.cc
  dataset.cc
  synthesis.cc
  trainer.cc
  train_command.cc
)
target_include_directories(ffd_detector_core PUBLIC ${FFD_REPO_ROOT})
# Torch's headers as SYSTEM so our warning flags do not apply to them.
get_target_property(FFD_TORCH_INCLUDES torch INTERFACE_INCLUDE_DIRECTORIES)
if(FFD_TORCH_INCLUDES)
  target_include_directories(ffd_detector_core SYSTEM PUBLIC ${FFD_TORCH_INCLUDES})
endif()
# eval/metrics: the trainer's validation AP is the COCO evaluator's.
target_link_libraries(ffd_detector_core PUBLIC ffd_common ${TORCH_LIBRARIES}
                                        PRIVATE ffd_eval_metrics ffdtb_warnings)

# Command-line tool of the core: train, summary, bench (works on the bare GPU machine).
add_executable(ffd_train tools/ffd_train.cc)
target_link_libraries(ffd_train PRIVATE ffd_detector_core CLI11::CLI11 ffdtb_warnings)

# The Detector-facing library: the Detector interface, its registry and the detectors (FFD in
# OpenCV dnn or LibTorch eager, any ONNX detector, the colour baseline in OpenCV, the oracle); tests link against it. Standalone
# (the GPU box) it needs OpenCV too and falls back to the bare core when there is none.
if(FFD_DETECTOR_STANDALONE)
  find_package(OpenCV QUIET COMPONENTS core imgproc dnn)
endif()
if(OpenCV_FOUND)
  add_library(ffd_detector STATIC
    color_detector.cc
    detector.cc
    detector_config.cc
    ffd_detector.cc
    onnx_detector.cc
    onnx_layouts.cc
    oracle_detector.cc
    registry.cc
  )
  target_include_directories(ffd_detector SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(ffd_detector PUBLIC ffd_detector_core PRIVATE ${OpenCV_LIBS} ffdtb_warnings)
else()
  message(STATUS "detector: OpenCV not found, ffd_detector is the core only (no Detector registry)")
  add_library(ffd_detector INTERFACE)
  target_link_libraries(ffd_detector INTERFACE ffd_detector_core)
endif()

if(FFD_DETECTOR_STANDALONE)
  find_package(GTest QUIET)
  if(GTest_FOUND)
    enable_testing()
    include(GoogleTest)
    function(ffdtb_add_gtest target)
      cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
      add_executable(${target} ${T_SOURCES})
      target_link_libraries(${target} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main ffdtb_warnings)
      gtest_discover_tests(${target} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 120)
    endfunction()
    add_subdirectory(${FFD_REPO_ROOT}/tests/detector ${CMAKE_BINARY_DIR}/tests/detector)
  endif()
endif()
