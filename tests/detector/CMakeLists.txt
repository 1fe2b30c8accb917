# FFD core tests. The unit suite stays in seconds; the overfitting run is labelled slow.
ffdtb_add_gtest(ffd_detector_unit_test
  SOURCES core_test.cc
  LIBS ffd_detector
  LABELS unit)
