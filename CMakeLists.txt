cmake_minimum_required(VERSION 3.18)
project(ffdtb VERSION 0.1.0 LANGUAGES C CXX)

# One folder, one library. Each module is built when the packages it needs are found, so a bare
# machine (the GPU box: only CMake, a compiler and what we carry) still builds sim/ and the renderer
# benchmark. FFDTB_REQUIRE_ALL turns a missing package into an error; the README's commands set it.
option(FFDTB_REQUIRE_ALL "Fail configuration when any module's dependencies are missing" OFF)
option(FFDTB_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FFDTB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FFDTB_WERROR "Treat compiler warnings as errors" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Warnings for our own targets only (third-party headers are included as SYSTEM by their targets).
add_library(ffdtb_warnings INTERFACE)
target_compile_options(ffdtb_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                                -Wcast-align -Wunused -Woverloaded-virtual)
if(FFDTB_WERROR)
  target_compile_options(ffdtb_warnings INTERFACE -Werror)
endif()
if(FFDTB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FfdtbDependencies)

# The repository root, so tools and tests find assets/ without an install step: one generated
# header (ffdtb/source_dir.h) for the few files that need it.
set(FFDTB_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
configure_file(cmake/source_dir.h.in ${PROJECT_BINARY_DIR}/generated/ffdtb/source_dir.h @ONLY)
add_library(ffdtb_source_dir INTERFACE)
target_include_directories(ffdtb_source_dir INTERFACE ${PROJECT_BINARY_DIR}/generated)

add_subdirectory(common)
add_subdirectory(sim)
foreach(module scenes detector controller eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

if(FFDTB_BUILD_TESTS AND GTest_FOUND)
  enable_testing()
  add_subdirectory(tests)
endif()

ffdtb_print_summary()
