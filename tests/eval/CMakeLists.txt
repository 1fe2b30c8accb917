ffdtb_add_gtest(eval_cli_test
  SOURCES cli_test.cc
  LIBS ffd_eval
  LABELS unit)
target_compile_definitions(eval_cli_test PRIVATE FFDTB_BIN="$<TARGET_FILE:ffdtb>")
add_dependencies(eval_cli_test ffdtb)
