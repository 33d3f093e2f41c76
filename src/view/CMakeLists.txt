# The page's files become string literals of a generated source, rebuilt when one of them changes.
set(page_files ${CMAKE_CURRENT_SOURCE_DIR}/page/index.html ${CMAKE_CURRENT_SOURCE_DIR}/page/view.js
               ${CMAKE_CURRENT_SOURCE_DIR}/page/view.css)
set(page_source ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp)
add_custom_command(
  OUTPUT ${page_source}
  COMMAND ${CMAKE_COMMAND} "-DFILES=${page_files}" -DOUTPUT=${page_source} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  DEPENDS ${page_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  COMMENT "Embedding the view page"
  VERBATIM)

# The page's messages and the daemon's debug stream of them: what ugvwatchd links.
ugvwatch_add_module(ugvwatch_view_stream
  SOURCES cycle_message.cpp debug_stream.cpp
  PUBLIC_LIBS ugvwatch_pipeline ugvwatch_output
  PRIVATE_LIBS ugvwatch_common spdlog::spdlog fmt::fmt opencv_imgproc)

# The viewer: the HTTP + WebSocket server with the page, and the replay's pacer.
ugvwatch_add_module(ugvwatch_view
  SOURCES view_server.cpp replay_pacer.cpp stream_relay.cpp ${page_source}
  PUBLIC_LIBS ugvwatch_view_stream
  PRIVATE_LIBS Boost::headers spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json)
