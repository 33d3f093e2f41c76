#include "ugvwatch/output/message_line.hpp"

#include <fmt/format.h>

#include <ctime>
#include <iterator>

#include "ugvwatch/common/escape.hpp"

namespace ugvwatch::output {
namespace {

// The node name is the sender's: escaped, as everything untrusted that is shown
// (docs/reliability.md, "Logs").
std::string terminal_safe(std::string_view text) { return escape_bytes(text); }

std::string detection_line(const DetectionMessage& m) {
  std::string line =
      fmt::format("{} #{} detection {} {} {} {}", terminal_safe(m.node), m.seq, local_clock_text(m.stamp_ns),
                  m.alarm ? "ALARM" : "clear", m.humans.size(), m.humans.size() == 1 ? "human" : "humans");
  for (std::size_t i = 0; i < m.humans.size(); ++i) {
    const auto& h = m.humans[i];
    line += i == 0 ? ": " : ", ";
    fmt::format_to(std::back_inserter(line), "id{} ({:.2f},{:.2f}) {:.1f}m {:.1f}\u00b0 p={:.2f} {}", h.id,
                   h.x, h.y, h.range, h.bearing_deg, h.p, h.p_camera ? "cam" : "laser");
    if (h.vx && h.vy) fmt::format_to(std::back_inserter(line), " v=({:.2f},{:.2f})m/s", *h.vx, *h.vy);
  }
  if (m.truncated) line += " (truncated: farther humans left out)";
  return line;
}

std::string heartbeat_line(const HeartbeatMessage& m) {
  std::string line = fmt::format(
      "{} #{} heartbeat laser {} camera {} {:.1f} scans/s {:.1f} frames/s {:.1f} cycles/s dropped {} scans "
      "{} "
      "frames p99 {:.2f} ms",
      terminal_safe(m.node), m.seq, to_string(m.laser), to_string(m.camera), m.scans_hz, m.frames_hz,
      m.cycles_hz, m.dropped_scans, m.dropped_frames, m.latency_ms_p99);
  if (m.shedding.value_or(false)) line += " SHEDDING";
  if (m.uptime_s) fmt::format_to(std::back_inserter(line), " up {:.0f} s", *m.uptime_s);
  if (m.send_errors.value_or(0) > 0)
    fmt::format_to(std::back_inserter(line), " send errors {}", *m.send_errors);
  if (m.record_errors.value_or(0) > 0)
    fmt::format_to(std::back_inserter(line), " RECORDING LOST {}", *m.record_errors);
  if (m.camera_reason) fmt::format_to(std::back_inserter(line), " (camera: {})", terminal_safe(*m.camera_reason));
  if (m.mqtt) fmt::format_to(std::back_inserter(line), " mqtt {}", to_string(*m.mqtt));
  if (m.mqtt_dropped.value_or(0) > 0) fmt::format_to(std::back_inserter(line), " dropped {} on mqtt", *m.mqtt_dropped);
  if (m.mqtt_reason) fmt::format_to(std::back_inserter(line), " (mqtt: {})", terminal_safe(*m.mqtt_reason));
  return line;
}

}  // namespace

std::string local_clock_text(std::int64_t realtime_ns) {
  const std::time_t seconds = static_cast<std::time_t>(realtime_ns / 1'000'000'000);
  const auto millis = (realtime_ns % 1'000'000'000) / 1'000'000;
  std::tm local{};
  localtime_r(&seconds, &local);
  return fmt::format("{:02}:{:02}:{:02}.{:03}", local.tm_hour, local.tm_min, local.tm_sec, millis);
}

std::string message_line(const AlarmMessage& message) {
  if (const auto* detection = std::get_if<DetectionMessage>(&message)) return detection_line(*detection);
  return heartbeat_line(std::get<HeartbeatMessage>(message));
}

}  // namespace ugvwatch::output
