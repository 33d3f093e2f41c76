ugvwatch_add_module(ugvwatch_daemon
  SOURCES daemon.cpp components.cpp reload.cpp alarm_sink.cpp vision_stage.cpp service_notifier.cpp odometry_input.cpp
  PUBLIC_LIBS ugvwatch_config ugvwatch_pipeline ugvwatch_output ugvwatch_replay_laser ugvwatch_wiring
    ugvwatch_vision ugvwatch_camera ugvwatch_replay_camera ugvwatch_tracking ugvwatch_view_stream
  PRIVATE_LIBS PkgConfig::SYSTEMD nlohmann_json::nlohmann_json)

add_executable(ugvwatchd main.cpp)
target_link_libraries(ugvwatchd PRIVATE ugvwatch_daemon CLI11::CLI11)
ugvwatch_set_warnings(ugvwatchd)
install(TARGETS ugvwatchd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
