ugvwatch_test(test_view SOURCES test_view_server.cpp test_replay_pacer.cpp test_cycle_message.cpp test_debug_stream.cpp test_image_pacing.cpp
  LIBS ugvwatch_view Boost::headers nlohmann_json::nlohmann_json opencv_imgcodecs TIMEOUT 60)

# The page in a real browser against `ugvwatch view --replay`, and on a running daemon's debug
# stream (absent from a partial build). Not in
# the sanitizer trees: there it would cost a sanitized build of the whole tool and its replay for
# what test_view already covers of the server's threads; the browser sees the same bytes.
if(TARGET ugvwatch AND NOT UGVWATCH_SANITIZE)
  ugvwatch_test(test_view_browser SOURCES test_view_browser.cpp test_view_live.cpp
    LIBS ugvwatch_output Boost::headers nlohmann_json::nlohmann_json opencv_imgcodecs TIMEOUT 120)
  target_compile_definitions(test_view_browser PRIVATE UGVWATCH_CLI_PATH="$<TARGET_FILE:ugvwatch>"
    UGVWATCH_DAEMON_PATH="$<TARGET_FILE:ugvwatchd>")
  add_dependencies(test_view_browser ugvwatch ugvwatchd)
endif()
