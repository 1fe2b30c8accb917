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

# ffdtb_add_include_boundary_test(NAME FOLDER REGEX): fails when any file under FOLDER (relative to
# the repository root) has an #include line matching the extended regular expression REGEX, so a
# row of ARCHITECTURE.md's dependency table ("must not depend on") is checked on every run.
function(ffdtb_add_include_boundary_test name folder regex)
  add_test(NAME ${name}
           COMMAND sh -c "! grep -rnE '#include *[<\"](${regex})' '${PROJECT_SOURCE_DIR}/${folder}'")
  set_tests_properties(${name} PROPERTIES LABELS unit)
endfunction()

# Each module's suites, when the module's library is built (its packages were found).
foreach(pair common:ffd_common sim:ffd_sim scenes:ffd_scenes detector:ffd_detector
             controller:ffd_controller eval:ffd_eval_metrics)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 module)
  list(GET pair 1 library)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND TARGET ${library})
    add_subdirectory(${module})
  endif()
endforeach()
