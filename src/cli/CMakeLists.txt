get_property(bench_cases GLOBAL PROPERTY UGVWATCH_BENCHMARK_CASES)
set(bench_objects)
foreach(cases ${bench_cases})
  list(APPEND bench_objects $<TARGET_OBJECTS:${cases}>)
endforeach()

add_executable(ugvwatch
  main.cpp
  interrupt.cpp
  scip_dump_command.cpp
  sim_command.cpp
  record_command.cpp
  config_options.cpp
  output_file.cpp
  bench_command.cpp
  listen_command.cpp
  train_vision_command.cpp
  train_laser_command.cpp
  eval_command.cpp
  calibrate_camera_command.cpp
  calibrate_extrinsic_command.cpp
  view_command.cpp
  ${bench_objects})
target_include_directories(ugvwatch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ugvwatch PRIVATE
  ugvwatch_output
  ugvwatch_common ugvwatch_hokuyo ugvwatch_sim_sources ugvwatch_sim_camera ugvwatch_replay_laser ugvwatch_wiring ugvwatch_vision_synthesis ugvwatch_vision_training ugvwatch_evaluation CLI11::CLI11 benchmark::benchmark ${bench_cases})
target_link_libraries(ugvwatch PRIVATE ugvwatch_calibration ugvwatch_tracking_evaluation ugvwatch_daemon ugvwatch_view)
ugvwatch_set_warnings(ugvwatch)
# CLI11 is header-only and large; every subcommand file includes it.
target_precompile_headers(ugvwatch PRIVATE <CLI/CLI.hpp> <spdlog/spdlog.h> <fmt/format.h>)
# Each subcommand's file keeps its own Options and run() in an anonymous namespace, which a unity
# batch would merge into one.
set_target_properties(ugvwatch PROPERTIES UNITY_BUILD OFF)
install(TARGETS ugvwatch RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
