# FFD core tests. The unit suite stays in seconds; the overfitting run is labelled slow.
ffdtb_add_gtest(ffd_detector_unit_test
  SOURCES core_test.cc torch_test.cc synthesis_test.cc
  LIBS ffd_detector
  LABELS unit)
ffdtb_add_gtest(ffd_detector_slow_test
  SOURCES training_test.cc
  LIBS ffd_detector
  LABELS slow)
# The Detector interface, registry and detectors (ffd_detector is a real library only with OpenCV).
if(TARGET ffd_detector AND OpenCV_FOUND)
  ffdtb_add_gtest(detector_interface_test
    SOURCES detector_interface_test.cc
    LIBS ffd_detector
    LABELS unit)
endif()
# ONNX export (read back through OpenCV dnn), the onnx detector, the protobuf reader, layouts.
if(TARGET ffd_detector AND OpenCV_FOUND)
  ffdtb_add_gtest(onnx_test
    SOURCES onnx_test.cc
    LIBS ffd_detector ${OpenCV_LIBS}
    LABELS unit)
  target_include_directories(onnx_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()

# detector/ runs unchanged on a real vehicle: no MuJoCo, sim/, scenes/, controller/ or eval/ but
# its metrics (the trainer's validation AP is the COCO evaluator's).
if(COMMAND ffdtb_add_include_boundary_test)  # not in the standalone (GPU machine) build
  ffdtb_add_include_boundary_test(detector_includes_no_simulation detector
    "mujoco|sim/|scenes/|controller/|eval/(effects|runner|experiment|report|tool)/")
endif()
