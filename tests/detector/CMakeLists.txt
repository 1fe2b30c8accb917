# FFD core tests. The unit suite stays in seconds; the overfitting run is labelled slow.
ffdtb_add_gtest(ffd_detector_unit_test
  SOURCES core_test.cc torch_test.cc synthesis_test.cc
  LIBS ffd_detector
  LABELS unit)
ffdtb_add_gtest(ffd_detector_slow_test
  SOURCES training_test.cc
  LIBS ffd_detector
  LABELS slow)
