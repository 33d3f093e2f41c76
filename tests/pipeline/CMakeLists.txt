ugvwatch_test(test_pipeline SOURCES test_synchronizer.cpp test_shedding.cpp test_boundaries.cpp test_stage_update.cpp
  test_alarm_confirmation.cpp test_human_hysteresis.cpp
  LIBS ugvwatch_pipeline ugvwatch_sim_scene ugvwatch_config)
