// Messages shaped like the examples of docs/alarms.md, for the output tests.
#pragma once

#include <cmath>
#include <numbers>

#include "ugvwatch/output/alarm_types.hpp"

namespace ugvwatch::output::testing {

// A human at (x, y) with range and bearing computed from the position, as the pipeline does.
inline HumanReport human_at(std::uint64_t id, double x, double y) {
  HumanReport h;
  h.id = id;
  h.x = x;
  h.y = y;
  h.range = std::hypot(x, y);
  h.bearing_deg = std::atan2(y, x) * 180.0 / std::numbers::pi;
  h.p_laser = 0.81;
  h.p_camera = 0.93;
  h.p = 0.87;
  h.in_camera = true;
  return h;
}

inline DetectionMessage contract_detection() {
  DetectionMessage m;
  m.node = "ugv1";
  m.seq = 1234;
  m.stamp_ns = 1765700000123456789;
  m.sent_ns = 1765700000125000000;
  m.fusion = "mean";
  m.alarm = true;
  m.humans.push_back(human_at(7, 6.40, 1.92));
  return m;
}

inline HeartbeatMessage contract_heartbeat() {
  HeartbeatMessage m;
  m.node = "ugv1";
  m.seq = 1235;
  m.sent_ns = 1765700001000000000;
  m.laser = SensorState::ok;
  m.camera = SensorState::ok;
  m.scans_hz = 40.0;
  m.frames_hz = 60.0;
  m.cycles_hz = 40.0;
  m.dropped_scans = 0;
  m.dropped_frames = 3;
  m.latency_ms_p99 = 6.2;
  return m;
}

}  // namespace ugvwatch::output::testing
