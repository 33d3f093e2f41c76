ugvwatch_add_module(ugvwatch_common
  SOURCES logging.cpp escape.cpp repeat_limiter.cpp result.cpp number_text.cpp grey_jpeg.cpp
  PUBLIC_LIBS spdlog::spdlog fmt::fmt Threads::Threads
  PRIVATE_LIBS JPEG::JPEG)
