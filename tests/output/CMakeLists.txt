ugvwatch_test(test_output
  SOURCES
    test_encoder.cpp
    test_parser.cpp
    test_sequence_tracker.cpp
    test_udp_sender.cpp
  LIBS ugvwatch_output nlohmann_json::nlohmann_json
  TIMEOUT 60)

# The listen client end to end needs the built command-line tool (absent from a partial build).
if(TARGET ugvwatch)
  ugvwatch_test(test_output_listen SOURCES test_listen.cpp LIBS ugvwatch_output TIMEOUT 60)
  target_compile_definitions(test_output_listen PRIVATE UGVWATCH_CLI_PATH="$<TARGET_FILE:ugvwatch>")
  add_dependencies(test_output_listen ugvwatch)
endif()
