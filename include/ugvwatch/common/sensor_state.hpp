// The health of one sensor as reported in the heartbeat (docs/alarms.md).
#pragma once

#include <string_view>

namespace ugvwatch {

enum class SensorState { ok, stale, down, off };

constexpr std::string_view to_string(SensorState s) {
  switch (s) {
    case SensorState::ok: return "ok";
    case SensorState::stale: return "stale";
    case SensorState::down: return "down";
    case SensorState::off: return "off";
  }
  return "unknown";
}

}  // namespace ugvwatch
