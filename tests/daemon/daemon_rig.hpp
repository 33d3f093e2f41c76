// Test support: a simulated sensor, a UDP receiver on loopback and an in-process daemon wired to
// both, the way ugvwatchd is wired on a vehicle.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "support/debug_stream_collector.hpp"
#include "ugvwatch/config/load.hpp"
#include "ugvwatch/daemon/daemon.hpp"
#include "ugvwatch/frame.hpp"
#include "ugvwatch/output/datagram_parser.hpp"
#include "ugvwatch/output/datagram_receiver.hpp"
#include "ugvwatch/sim/scene_scan_source.hpp"
#include "ugvwatch/sim/simulated_sensor.hpp"

namespace ugvwatch::testing {

// The shipped model: trained on real recordings, at the shipped laser_model.threshold.
inline std::string shipped_laser_model() {
  return (std::filesystem::path(UGVWATCH_SOURCE_DIR) / "models" / "laser-model.txt").string();
}

// The simulator's model (trained on simulated UTM-30LX-EW scenes only) and its operating point:
// what the tests of the daemon's mechanics on simulated scenes run with, so that they do not
// depend on how the real-data model does on simulated people (docs/evaluation.md).
inline std::string simulator_laser_model() {
  if (const char* override = std::getenv("UGVWATCH_TEST_LASER_MODEL")) return override;
  return (std::filesystem::path(UGVWATCH_SOURCE_DIR) / "models" / "laser-model-sim.txt").string();
}
inline constexpr const char* kSimulatorModelThreshold = "0.5";

class UdpCollector {
 public:
  UdpCollector() {
    output::ReceiverOptions options;
    options.bind = output::parse_bind_address("127.0.0.1:0").value();
    auto opened = output::DatagramReceiver::open(options);
    if (!opened) throw std::runtime_error(opened.error().message);
    receiver_ = std::move(opened).value();
  }
  [[nodiscard]] std::uint16_t port() const { return receiver_->local_address().port(); }

  // Receives until `duration` passed; every datagram must parse.
  std::vector<output::AlarmMessage> collect(std::chrono::milliseconds duration, std::vector<std::string>* raw = nullptr) {
    return collect_at_least(0, duration, duration, raw);
  }

  // Receives for at least `duration` and until `detections` detection datagrams came, but no longer
  // than `timeout`: a window of so many cycles, however slowly a loaded machine runs them.
  std::vector<output::AlarmMessage> collect_at_least(std::size_t detections, std::chrono::milliseconds duration,
                                                     std::chrono::milliseconds timeout,
                                                     std::vector<std::string>* raw = nullptr) {
    std::vector<output::AlarmMessage> out;
    std::size_t detections_seen = 0;
    const auto start = std::chrono::steady_clock::now();
    const auto done = [&] {
      const auto now = std::chrono::steady_clock::now();
      return now >= start + timeout || (now >= start + duration && detections_seen >= detections);
    };
    while (!done()) {
      auto got = receiver_->receive(std::chrono::milliseconds(50));
      if (!got || !got.value()) continue;
      const std::string text(got.value()->bytes);
      auto parsed = output::parse_datagram(text);
      if (!parsed) throw std::runtime_error("invalid datagram: " + parsed.error().to_string() + ": " + text);
      if (raw) raw->push_back(text);
      if (std::holds_alternative<output::DetectionMessage>(parsed.value())) ++detections_seen;
      out.push_back(std::move(parsed).value());
    }
    return out;
  }

 private:
  std::unique_ptr<output::DatagramReceiver> receiver_;
};

inline config::Config daemon_config(std::uint16_t laser_port, std::uint16_t alarm_port,
                                    std::vector<std::string> extra = {}) {
  std::vector<std::string> sets = {
      "laser.address=\"tcp://127.0.0.1:" + std::to_string(laser_port) + "\"",
      "camera.backend=\"none\"",
      "alarm.destinations=[\"127.0.0.1:" + std::to_string(alarm_port) + "\"]",
      "laser_model.path=\"" + simulator_laser_model() + "\"",
      std::string("laser_model.threshold=") + kSimulatorModelThreshold,
      "laser.reconnect_backoff_min_ms=20",
  };
  // A model under evaluation comes with its own operating point.
  if (const char* threshold = std::getenv("UGVWATCH_TEST_LASER_THRESHOLD"))
    sets.push_back("laser_model.threshold=" + std::string(threshold));
  sets.insert(sets.end(), extra.begin(), extra.end());
  auto config = config::config_from_overrides(sets);
  if (!config) throw std::runtime_error(config.error_text());
  return std::move(config).value();
}

// A 752 x 480 camera frame of pseudo-random texture that changes with the scene time: every cluster
// in view gives the HOG windows work, frame after frame (load tests, replay tests).
inline void textured_frame(std::int64_t scene_ns, Frame& frame) {
  frame.width = 752;
  frame.height = 480;
  frame.stride = 752;
  frame.pixels.resize(752u * 480u);
  for (std::size_t i = 0; i < frame.pixels.size(); ++i)
    frame.pixels[i] = static_cast<std::uint8_t>((i * 2654435761u + static_cast<std::uint64_t>(scene_ns)) >> 13);
}

// Runs a Daemon on a thread of its own; stops it on destruction.
class DaemonThread {
 public:
  DaemonThread(daemon::DaemonOptions options, config::Config config) {
    options.handle_signals = false;
    daemon_ = std::make_unique<daemon::Daemon>(options, std::move(config));
  }
  daemon::Daemon& daemon() { return *daemon_; }
  void start() {
    thread_ = std::thread([this] { exit_code_ = daemon_->run(); });
  }
  int stop() {
    daemon_->request_stop();
    if (thread_.joinable()) thread_.join();
    return exit_code_;
  }
  int join() {
    if (thread_.joinable()) thread_.join();
    return exit_code_;
  }
  ~DaemonThread() { stop(); }

 private:
  std::unique_ptr<daemon::Daemon> daemon_;
  std::thread thread_;
  int exit_code_ = -1;
};

}  // namespace ugvwatch::testing
