ffdtb_add_gtest(scenes_unit_test
  SOURCES coco_test.cc scene_spec_test.cc generate_test.cc look_test.cc stem_test.cc
  LIBS ffd_scenes
  LABELS unit)
ffdtb_add_gtest(scenes_render_test
  SOURCES label_test.cc render_determinism_test.cc
  LIBS ffd_scenes
  LABELS render)
