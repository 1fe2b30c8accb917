ffdtb_add_gtest(scenes_unit_test
  SOURCES coco_test.cc scene_spec_test.cc generate_test.cc look_test.cc stem_test.cc
  LIBS ffd_scenes
  LABELS unit)
ffdtb_add_gtest(scenes_render_test
  SOURCES label_test.cc render_determinism_test.cc
  LIBS ffd_scenes
  LABELS render)

# scenes/ builds on sim/ and the base, never on the systems under test or on eval/.
ffdtb_add_include_boundary_test(scenes_includes_neither_detector_nor_controller scenes
  "detector/|controller/|eval/")
