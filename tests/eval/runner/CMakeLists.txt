# Episode runner (issue 7): setup pieces (fast), then whole episodes (rendering, a minute each).
if(TARGET ffd_eval_runner)
  ffdtb_add_gtest(eval_episode_setup_test
    SOURCES episode_setup_test.cc episode_video_test.cc
    LIBS ffd_eval_runner
    LABELS unit)
  ffdtb_add_gtest(eval_episode_test
    SOURCES episode_test.cc
    LIBS ffd_eval_runner
    LABELS render slow)
endif()
