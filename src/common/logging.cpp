#include "ugvwatch/common/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace ugvwatch {

bool configure_logging(std::string_view level) {
  const auto parsed = spdlog::level::from_str(std::string(level));
  if (parsed == spdlog::level::off && level != "off") return false;
  // Again on a reload (node.log_level): the one logger stays, only its level changes.
  auto logger = spdlog::get("ugvwatch");
  if (!logger) logger = spdlog::stderr_color_mt("ugvwatch");
  spdlog::set_default_logger(logger);
  spdlog::set_level(parsed);
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
  return true;
}

}  // namespace ugvwatch
