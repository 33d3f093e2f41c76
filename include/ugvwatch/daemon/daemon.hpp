// ugvwatchd: wires the configured parts together and runs them until told to stop.
//
//   laser driver (live) or laser replay ─► pipeline ─► alarm sink ─► UDP
//                               └─► recorder (optional)
//   main thread: signals (SIGTERM/SIGINT stop, SIGHUP reload), 1 Hz heartbeat, systemd
//   notifications and the watchdog, which is pinged only while the pipeline thread makes progress.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ugvwatch/camera/camera.hpp"
#include "ugvwatch/common/result.hpp"
#include "ugvwatch/config/config.hpp"
#include "ugvwatch/daemon/cycle_observer.hpp"
#include "ugvwatch/pipeline/pipeline.hpp"

namespace ugvwatch::daemon {

struct Components;

struct DaemonOptions {
  std::string config_file;              // "" = built-in defaults
  std::vector<std::string> overrides;   // --set, reapplied on reload
  std::string log_level;                // --log-level: "" = node.log_level (which a reload then changes)
  std::string replay_directory;         // "" = live sensors
  double replay_speed = 1.0;            // 0 = as fast as possible
  int replay_passes = 1;                // the recording played this many times in a row (soak runs)
  bool handle_signals = true;           // false in tests that run the daemon in-process
  // Makes the camera instead of the configured backend (a simulated camera in tests and tools);
  // used only when camera.backend is not "none".
  std::function<std::unique_ptr<camera::Camera>(camera::CameraCallbacks)> camera_factory;
  // Sees every cycle after its datagram (`ugvwatch view`, docs/view.md); unset: nothing watches.
  CycleObserver cycle_observer;
};

class Daemon {
 public:
  Daemon(DaemonOptions options, config::Config config);
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  // Runs until stopped (or, on replay, until the recording is processed). Returns the exit code:
  // 0 clean stop, 1 when a component could not start.
  int run();

  // Thread-safe; what SIGTERM and SIGHUP do.
  void request_stop();
  void request_reload();

  // Test hook, applied to the pipeline (and to every pipeline a reload builds).
  void set_before_cycle_hook(std::function<void()> hook);

  [[nodiscard]] std::uint64_t cycles() const;
  // The pipeline's figures as of the last main-loop tick (for benchmarks and diagnostics).
  [[nodiscard]] pipeline::PipelineStats pipeline_stats() const;

 private:
  Result<std::unique_ptr<Components>> build(const config::Config& config);
  // --replay: the threads that read the recording's laser (and camera) streams into the pipeline.
  Status start_replay(Components& c);
  // Applies the configuration file again, each change by its scope (docs/configuration.md);
  // returns the status line for systemd.
  std::string reload();
  void tick(Components& c);

  DaemonOptions options_;
  config::Config config_;
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> reload_requested_{false};
  std::function<void()> before_cycle_;
  std::unique_ptr<Components> components_;
  std::atomic<std::uint64_t> cycles_{0};
  mutable std::mutex stats_mutex_;
  pipeline::PipelineStats stats_;
};

}  // namespace ugvwatch::daemon
