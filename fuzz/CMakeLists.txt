# Fuzz targets (docs/reliability.md). With FFDTB_FUZZ (clang, scripts/fuzz.sh): libFuzzer binaries
# under ASan + UBSan. In every other build each target is a replay tool, and its seeds and the
# crashers kept as regression inputs run as a unit test.
set(FFDTB_FUZZ_TARGETS "" CACHE INTERNAL "")

function(ffdtb_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${name}.cc ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${F_LIBS} ffdtb_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  if(FFDTB_FUZZ)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${name} PRIVATE replay_main.cc)
    if(FFDTB_BUILD_TESTS AND GTest_FOUND)
      add_test(NAME ${name}_regressions
               COMMAND ${name} ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name}
                       ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      set_tests_properties(${name}_regressions PROPERTIES LABELS unit)
    endif()
  endif()
  set(FFDTB_FUZZ_TARGETS ${FFDTB_FUZZ_TARGETS} ${name} CACHE INTERNAL "")
endfunction()

# Torch-free readers: their sources alone.
ffdtb_fuzz_target(fuzz_detector_config SOURCES ${PROJECT_SOURCE_DIR}/detector/detector_config.cc
  LIBS ffd_common)
ffdtb_fuzz_target(fuzz_onnx SOURCES ${PROJECT_SOURCE_DIR}/detector/onnx_proto.cc)

if(TARGET ffd_detector_core)
  ffdtb_fuzz_target(fuzz_safetensors LIBS ffd_detector_core)
elseif(FFDTB_FUZZ AND Torch_FOUND)
  # The weights reader and what its file's other half (LoadModel) needs, compiled here: the fuzz
  # build leaves out the rest of detector/.
  ffdtb_fuzz_target(fuzz_safetensors
    SOURCES ${PROJECT_SOURCE_DIR}/detector/safetensors.cc
            ${PROJECT_SOURCE_DIR}/detector/config.cc ${PROJECT_SOURCE_DIR}/detector/model.cc
    LIBS ffd_common ${TORCH_LIBRARIES})
  get_target_property(_torch_includes torch INTERFACE_INCLUDE_DIRECTORIES)
  if(_torch_includes)
    target_include_directories(fuzz_safetensors SYSTEM PRIVATE ${_torch_includes})
  endif()
endif()

if(TARGET ffd_scenes)
  ffdtb_fuzz_target(fuzz_scene_spec LIBS ffd_scenes)
endif()

if(TARGET ffd_eval_metrics)
  ffdtb_fuzz_target(fuzz_coco LIBS ffd_eval_metrics)
  # The tool's packed-dataset reader (eval/tool/), its one source: the rest of the tool is not
  # needed to read a file.
  ffdtb_fuzz_target(fuzz_packed_dataset SOURCES ${PROJECT_SOURCE_DIR}/eval/tool/packed_dataset.cc
                    LIBS ffd_eval_metrics ffd_common)
endif()
if(TARGET ffd_eval_experiment)
  ffdtb_fuzz_target(fuzz_scenario_yaml LIBS ffd_eval_experiment)
endif()

add_custom_target(fuzz_all DEPENDS ${FFDTB_FUZZ_TARGETS})
