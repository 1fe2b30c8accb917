ffdtb_add_gtest(eval_metrics_test
  SOURCES coco_evaluator_test.cc coco_io_test.cc
  LIBS ffd_eval
  LABELS unit)
