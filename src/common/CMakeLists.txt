ugvwatch_add_module(ugvwatch_common
  SOURCES logging.cpp escape.cpp repeat_limiter.cpp result.cpp number_text.cpp
  PUBLIC_LIBS spdlog::spdlog fmt::fmt Threads::Threads)
