ffdtb_add_gtest(common_test
  SOURCES box_test.cc file_io_test.cc parallel_for_test.cc quantile_test.cc machine_info_test.cc
          safetensors_test.cc
  LIBS ffd_common
  LABELS unit)

# The base depends on nothing of ours and on none of the heavy packages (ARCHITECTURE.md).
ffdtb_add_include_boundary_test(common_includes_nothing_of_ours common
  "(sim|scenes|detector|controller|eval)/|mujoco|torch|opencv2|Eigen|btBullet")
