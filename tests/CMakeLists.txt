include(GoogleTest)

# ffdtb_add_gtest(TARGET SOURCES a.cc ... LIBS lib ... [LABELS unit|render|slow ...])
# One executable per module suite; each TEST becomes its own ctest entry (own process), so the
# renderer backends, which MuJoCo 2.2.2 allows only one of per process, can both be tested.
function(ffdtb_add_gtest target)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${target} ${T_SOURCES})
  target_link_libraries(${target} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main ffdtb_warnings)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ffdtb_source_dir)
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${target} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 120)
endfunction()

foreach(module sim scenes detector controller eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND TARGET ffd_${module})
    add_subdirectory(${module})
  endif()
endforeach()
