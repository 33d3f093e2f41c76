ugvwatch_test(test_daemon SOURCES test_daemon_e2e.cpp test_daemon_systemd.cpp test_daemon_replay.cpp test_daemon_process.cpp test_daemon_sensor_setup.cpp test_daemon_real_scans.cpp test_daemon_camera.cpp test_daemon_faults.cpp
  test_daemon_frame_size.cpp test_daemon_reload.cpp test_daemon_debug_stream.cpp
  LIBS ugvwatch_daemon ugvwatch_sim_sources ugvwatch_output ugvwatch_sim_camera ugvwatch_evaluation TIMEOUT 180)
target_compile_definitions(test_daemon PRIVATE UGVWATCH_DAEMON_PATH="$<TARGET_FILE:ugvwatchd>")
add_dependencies(test_daemon ugvwatchd)
# The model's CRC-32 in the heartbeat is checked against zlib's own.
find_package(ZLIB REQUIRED)
target_link_libraries(test_daemon PRIVATE ZLIB::ZLIB)
# The pedestrian sprites are cut out of OpenCV's sample video once and kept in the build tree.
target_compile_definitions(test_daemon PRIVATE UGVWATCH_TEST_CACHE="${CMAKE_CURRENT_BINARY_DIR}/cache")
# A GigE camera served on the loopback answers on its GVCP port, which only one camera can hold.
ugvwatch_test(test_daemon_gige SOURCES test_daemon_gige.cpp test_daemon_gige_frame_size.cpp
  LIBS ugvwatch_daemon ugvwatch_sim_sources ugvwatch_output ugvwatch_sim_camera ugvwatch_camera TIMEOUT 180
  RESOURCE_LOCK gige_loopback)
# The frame size tests start ugvwatchd itself and probe the fake camera's GVCP port.
target_compile_definitions(test_daemon_gige PRIVATE UGVWATCH_DAEMON_PATH="$<TARGET_FILE:ugvwatchd>")
add_dependencies(test_daemon_gige ugvwatchd)
target_include_directories(test_daemon_gige PRIVATE ${PROJECT_SOURCE_DIR}/drivers/camera)
# A cache of its own: the two binaries may run at the same time and each writes its cache once.
target_compile_definitions(test_daemon_gige PRIVATE UGVWATCH_TEST_CACHE="${CMAKE_CURRENT_BINARY_DIR}/cache-gige")
# The processes' logs under hostile input: ugvwatchd and the ugvwatch CLI (sim, scip-dump) as built.
ugvwatch_test(test_daemon_logs SOURCES test_daemon_logs.cpp
  LIBS ugvwatch_daemon ugvwatch_output TIMEOUT 180)
target_compile_definitions(test_daemon_logs PRIVATE UGVWATCH_DAEMON_PATH="$<TARGET_FILE:ugvwatchd>"
  UGVWATCH_CLI_PATH="$<TARGET_FILE:ugvwatch>")
add_dependencies(test_daemon_logs ugvwatchd ugvwatch)
# Replaces operator new to count allocations: a binary of its own, and only where no sanitizer
# runtime owns the allocator.
if(NOT UGVWATCH_SANITIZE)
  ugvwatch_test(test_daemon_allocations SOURCES test_daemon_allocations.cpp
    LIBS ugvwatch_daemon ugvwatch_output TIMEOUT 180)
  target_compile_definitions(test_daemon_allocations PRIVATE UGVWATCH_CLI_PATH="$<TARGET_FILE:ugvwatch>")
  add_dependencies(test_daemon_allocations ugvwatch)
endif()
# The vision stage on its own: its header is the daemon's, not the library's public one.
ugvwatch_test(test_vision_stage SOURCES test_vision_stage.cpp LIBS ugvwatch_daemon TIMEOUT 60)
target_include_directories(test_vision_stage PRIVATE ${PROJECT_SOURCE_DIR}/src/daemon)
# The serial transport as processes: `ugvwatch sim --pty`, `ugvwatch scip-dump --laser serial://`
# and ugvwatchd on the pty.
ugvwatch_test(test_daemon_serial SOURCES test_serial_processes.cpp
  LIBS ugvwatch_daemon ugvwatch_sim_sources ugvwatch_output TIMEOUT 120 RUN_SERIAL)
target_compile_definitions(test_daemon_serial PRIVATE UGVWATCH_DAEMON_PATH="$<TARGET_FILE:ugvwatchd>"
  UGVWATCH_CLI_PATH="$<TARGET_FILE:ugvwatch>")
add_dependencies(test_daemon_serial ugvwatchd ugvwatch)
