# Fuzz targets for every parser of untrusted input (docs/fuzzing.md). The entry functions form an
# ordinary library, so that every build replays the seed corpus as a test (fuzz_corpus); with
# UGVWATCH_FUZZ=ON (clang, see tools/fuzz) each target also becomes a libFuzzer executable.
option(UGVWATCH_FUZZ "Build the libFuzzer executables (clang; tools/fuzz sets the flags)" OFF)
find_package(ZLIB REQUIRED)

if(UGVWATCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "UGVWATCH_FUZZ needs clang (libFuzzer): configure with CMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Only the parsing code, compiled once more with the coverage instrumentation: the rest of those
  # modules (sockets, the live driver, the writers, the camera backends) would triple the build of
  # the fuzz tree and add no coverage. A source a parser comes to need shows up as a link error.
  add_library(ugvwatch_fuzz_parsers STATIC
    ${PROJECT_SOURCE_DIR}/drivers/hokuyo/scip_codec.cpp
    ${PROJECT_SOURCE_DIR}/drivers/hokuyo/scip_stream_parser.cpp
    ${PROJECT_SOURCE_DIR}/drivers/hokuyo/sensor_info.cpp
    ${PROJECT_SOURCE_DIR}/drivers/hokuyo/scan_decoder.cpp
    ${PROJECT_SOURCE_DIR}/drivers/hokuyo/device_clock.cpp
    ${PROJECT_SOURCE_DIR}/drivers/hokuyo/scan_stream.cpp
    ${PROJECT_SOURCE_DIR}/drivers/replay/file_window.cpp
    ${PROJECT_SOURCE_DIR}/drivers/replay/format.cpp
    ${PROJECT_SOURCE_DIR}/drivers/replay/frame_payload.cpp
    ${PROJECT_SOURCE_DIR}/drivers/replay/issue_log.cpp
    ${PROJECT_SOURCE_DIR}/drivers/replay/manifest.cpp
    ${PROJECT_SOURCE_DIR}/drivers/replay/record_layout.cpp
    ${PROJECT_SOURCE_DIR}/drivers/replay/recording_reader.cpp
    ${PROJECT_SOURCE_DIR}/drivers/replay/replay_clock.cpp
    ${PROJECT_SOURCE_DIR}/drivers/replay/stream_reader.cpp
    ${PROJECT_SOURCE_DIR}/drivers/replay/laser/laser_replay.cpp
    ${PROJECT_SOURCE_DIR}/drivers/replay/camera/camera_replay.cpp
    ${PROJECT_SOURCE_DIR}/drivers/camera/mono8_converter.cpp
    ${PROJECT_SOURCE_DIR}/src/output/datagram_parser.cpp
    ${PROJECT_SOURCE_DIR}/src/output/datagram_encoder.cpp
    ${PROJECT_SOURCE_DIR}/src/output/json_text.cpp)
  target_include_directories(ugvwatch_fuzz_parsers PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(ugvwatch_fuzz_parsers
    PUBLIC ugvwatch_common ugvwatch_config opencv_core
    PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json fmt::fmt opencv_imgproc opencv_imgcodecs)
  ugvwatch_set_warnings(ugvwatch_fuzz_parsers)
  set(parser_libs ugvwatch_fuzz_parsers)
else()
  set(parser_libs ugvwatch_hokuyo ugvwatch_replay_laser ugvwatch_replay_camera ugvwatch_config ugvwatch_output)
endif()

add_library(ugvwatch_fuzz_targets STATIC
  targets.cpp
  generated_seeds.cpp
  scan_stream_target.cpp
  scip_replies_target.cpp
  recording_target.cpp
  config_target.cpp
  datagram_target.cpp)
target_include_directories(ugvwatch_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ugvwatch_fuzz_targets PUBLIC ${parser_libs} PRIVATE ZLIB::ZLIB)
ugvwatch_set_warnings(ugvwatch_fuzz_targets)

add_executable(ugvwatch_fuzz_seeds seed_tool.cpp)
target_link_libraries(ugvwatch_fuzz_seeds PRIVATE ugvwatch_fuzz_targets)
ugvwatch_set_warnings(ugvwatch_fuzz_seeds)

if(UGVWATCH_FUZZ)
  foreach(target scan_stream scip_replies recording config datagram)
    add_executable(fuzz_${target} libfuzzer_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE UGVWATCH_FUZZ_TARGET="${target}")
    target_link_libraries(fuzz_${target} PRIVATE ugvwatch_fuzz_targets)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    ugvwatch_set_warnings(fuzz_${target})
  endforeach()
  add_custom_target(ugvwatch_fuzzers DEPENDS fuzz_scan_stream fuzz_scip_replies fuzz_recording fuzz_config
                                             fuzz_datagram ugvwatch_fuzz_seeds)
endif()

if(UGVWATCH_BUILD_TESTS)
  ugvwatch_test(test_fuzz_corpus SOURCES test_corpus.cpp LIBS ugvwatch_fuzz_targets SEQUENTIAL)
endif()
