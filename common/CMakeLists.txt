# common/: the base every module may use (ARCHITECTURE.md): atomic file writes, ParallelFor,
# quantiles, asset lookup, the machine line benchmarks print, invariant checks, ConfigError and,
# with yaml-cpp, the one YAML field visitor, and the safetensors format. It depends on the
# standard library, nlohmann_json (header-only) and yaml-cpp for the visitor, so detector/'s core
# builds on a machine that has LibTorch, CMake and the headers scripts/device_bundle.sh carries.
if(NOT FFD_REPO_ROOT)
  set(FFD_REPO_ROOT ${PROJECT_SOURCE_DIR})
endif()
add_library(ffd_common STATIC
  assets.cc
  file_io.cc
  check.cc
  machine_info.cc
  parallel_for.cc
  quantile.cc
)
target_include_directories(ffd_common PUBLIC ${FFD_REPO_ROOT})
target_compile_definitions(ffd_common PRIVATE FFDTB_SOURCE_DIR="${FFD_REPO_ROOT}"
                                              FFDTB_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# std::thread needs no -pthread with glibc >= 2.34 (Debian 12); leaving it out keeps every
# dependent's compile line, and so its ccache entries, as they were.
target_link_libraries(ffd_common PRIVATE ffdtb_warnings)
# The safetensors reader and writer (weights and packed datasets) with nlohmann_json, the YAML
# visitor with yaml-cpp too.
if(nlohmann_json_FOUND)
  target_sources(ffd_common PRIVATE safetensors.cc)
  target_link_libraries(ffd_common PUBLIC nlohmann_json::nlohmann_json)
endif()
if(yaml-cpp_FOUND AND nlohmann_json_FOUND)
  target_sources(ffd_common PRIVATE config_fields.cc)
  target_link_libraries(ffd_common PUBLIC yaml-cpp)
endif()
