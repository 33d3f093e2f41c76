ugvwatch_test(test_replay_laser SOURCES test_record_replay.cpp
  LIBS ugvwatch_replay_laser ugvwatch_sim_sources TIMEOUT 180)
# The byte layout of records, to cut a file at record boundaries.
target_include_directories(test_replay_laser PRIVATE ${PROJECT_SOURCE_DIR}/drivers/replay)
ugvwatch_test(test_replay_laser_fuzz_regressions SOURCES test_fuzz_regressions.cpp LIBS ugvwatch_replay_laser SEQUENTIAL)
