# coco_io_test also drives `ffdtb eval-detections` in process (RunCli), hence the tool library.
ffdtb_add_gtest(eval_metrics_test
  SOURCES coco_evaluator_test.cc coco_io_test.cc stats_test.cc
  LIBS ffd_eval_tool
  LABELS unit)

# COCOeval transliterated to plain Python (pycocotools is not installable here) against the tool.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND AND TARGET ffdtb)
  add_test(NAME eval_cocoeval_reference
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cocoeval_reference.py
                   $<TARGET_FILE:ffdtb> ${CMAKE_CURRENT_BINARY_DIR}/cocoeval_reference)
  set_tests_properties(eval_cocoeval_reference PROPERTIES LABELS unit TIMEOUT 300)
endif()
