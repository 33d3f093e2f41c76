ugvwatch_test(test_replay
  SOURCES
    replay_test_support.cpp
    test_recording_layout.cpp
    test_recording_roundtrip.cpp
    test_recording_damage.cpp
    test_recording_open_errors.cpp
    test_recording_writer_faults.cpp
    test_merged_events.cpp
    test_replay_clock.cpp
  LIBS ugvwatch_replay fmt::fmt)
