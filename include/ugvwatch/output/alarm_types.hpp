// The two alarm datagrams of docs/alarms.md as values: what the pipeline hands to the encoder and
// what the parser gives back to a client. Units and frames are those of the contract (metres and
// degrees in the laser frame, REP-103: x forward, y left, bearing positive to the left).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "ugvwatch/common/sensor_state.hpp"

namespace ugvwatch::output {

// The `v` of every datagram; it changes only with an incompatible change of the format.
inline constexpr int protocol_version = 1;

// The contract's limit, chosen to stay below a 1500-byte Ethernet MTU with IPv6 and tunnel headers.
inline constexpr std::size_t max_datagram_bytes = 1400;

struct HumanReport {
  std::uint64_t id = 0;  // track id with tracking on, else the cluster index in the scan
  double x = 0;          // m
  double y = 0;          // m
  double range = 0;      // m, from the laser
  double bearing_deg = 0;
  double p_laser = 0;
  std::optional<double> p_camera;  // absent: not seen by the camera; then p is p_laser alone
  double p = 0;                    // fused probability
  bool in_camera = false;
  std::optional<double> vx;  // m/s, with tracking on
  std::optional<double> vy;

  friend bool operator==(const HumanReport&, const HumanReport&) = default;
};

struct DetectionMessage {
  std::string node;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;  // CLOCK_REALTIME of the laser scan the humans come from
  std::int64_t sent_ns = 0;   // CLOCK_REALTIME when sent
  std::string fusion;         // "max", "mean" or "bayes"
  bool alarm = false;
  std::vector<HumanReport> humans;
  bool truncated = false;  // some humans (the farthest) did not fit in one datagram

  friend bool operator==(const DetectionMessage&, const DetectionMessage&) = default;
};

struct HeartbeatMessage {
  std::string node;
  std::uint64_t seq = 0;
  std::int64_t sent_ns = 0;
  SensorState laser = SensorState::off;
  SensorState camera = SensorState::off;
  double scans_hz = 0;
  double frames_hz = 0;
  double cycles_hz = 0;
  std::uint64_t dropped_scans = 0;
  std::uint64_t dropped_frames = 0;
  double latency_ms_p99 = 0;
  // Additions of this version (older clients ignore them). Optional in parsed messages, because a
  // sender of an older version does not send them.
  std::optional<bool> shedding;              // the pipeline is discarding work to keep up
  std::optional<double> uptime_s;            // since the daemon started: a small value after a restart
  std::optional<std::uint64_t> send_errors;  // datagrams that could not be sent, all destinations
  // Recording on: records (laser events, frames) lost since start because they could not be
  // written (disk full, I/O error) or the writer fell behind. Absent when not recording.
  std::optional<std::uint64_t> record_errors;
  // Why the camera is stale or down ("frame 2048x2048, calibration is for 4000x3000 ..."); absent
  // while it is ok or off.
  std::optional<std::string> camera_reason;
  // Why the laser is not ok (the last failure: refused, steps outside PP's range, ...); absent
  // while it is ok.
  std::optional<std::string> laser_reason;
  // The laser model the daemon runs (its path, and the CRC-32 of its bytes as 8 hex digits), so
  // that a site-adapted model is visible in the field.
  std::optional<std::string> laser_model;
  std::optional<std::string> laser_model_crc32;
  // With the fleet output configured (docs/mqtt.md): "ok" while connected to the broker, else
  // "down" with the reason (unreachable, refused, ...); detections dropped from its queue since
  // start. All three absent when MQTT is off.
  std::optional<SensorState> mqtt;
  std::optional<std::string> mqtt_reason;
  std::optional<std::uint64_t> mqtt_dropped;

  friend bool operator==(const HeartbeatMessage&, const HeartbeatMessage&) = default;
};

using AlarmMessage = std::variant<DetectionMessage, HeartbeatMessage>;

}  // namespace ugvwatch::output
