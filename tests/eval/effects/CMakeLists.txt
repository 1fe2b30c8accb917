if(TARGET ffd_eval_effects AND TARGET ffd_scenes)
  ffdtb_add_gtest(eval_effects_test
    SOURCES sensing_models_test.cc sensor_effects_test.cc wind_test.cc
    LIBS ffd_eval_effects
    LABELS unit)
endif()
