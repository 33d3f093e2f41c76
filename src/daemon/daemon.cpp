#include "ugvwatch/daemon/daemon.hpp"

#include <csignal>
#include <filesystem>
#include <functional>
#include <mutex>
#include <thread>

#include "components.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/daemon/service_notifier.hpp"
#include "ugvwatch/replay/camera_replay.hpp"
#include "ugvwatch/replay/laser_replay.hpp"
#include "ugvwatch/replay/recording_reader.hpp"
#include "ugvwatch/wiring/alarm_options.hpp"

namespace ugvwatch::daemon {

namespace {
constexpr auto kTick = std::chrono::milliseconds(50);

pipeline::PipelineOptions pipeline_options(const config::Config& c, bool replay) {
  pipeline::PipelineOptions o;
  o.timing = replay ? pipeline::Timing::replay : pipeline::Timing::live;
  o.scan_queue = static_cast<std::size_t>(c.pipeline.scan_queue);
  o.frame_queue = static_cast<std::size_t>(c.pipeline.frame_queue);
  o.sync.tolerance_ns = static_cast<std::int64_t>(config::sync_tolerance_ms(c) * 1e6);
  o.sync.max_wait_ns = static_cast<std::int64_t>(c.pipeline.max_frame_wait_ms) * 1'000'000;
  o.shed_policy = c.pipeline.shed_policy;
  const auto decision = decision_settings(c);
  o.fusion_rule = decision.fusion_rule;
  o.threshold = decision.threshold;
  o.laser_threshold = decision.laser_threshold;
  o.laser_hysteresis = decision.laser_hysteresis;
  o.zone = decision.zone;
  o.alarm_confirmation = decision.alarm_confirmation;
  o.frame_width = c.camera.width;
  o.frame_height = c.camera.height;
  return o;
}

// From the first to the last record of a recording's laser stream: how long one replay pass lasts.
replay::Result<std::int64_t> recording_span_ns(const std::string& dir) {
  auto reader = replay::RecordingReader::open(dir);
  if (!reader) return reader.error();
  std::optional<std::int64_t> first;
  std::int64_t last = 0;
  while (const auto event = reader.value().next_laser()) {
    if (!first) first = event->host_ns;
    last = event->host_ns;
  }
  return first ? last - *first : 0;
}

// Runs the body of a thread of ours inside a boundary: an exception is logged and handed to
// `failed`, never to std::terminate (docs/reliability.md).
template <typename Body, typename Failed>
void guarded(std::string_view thread_name, Body&& body, Failed&& failed) noexcept {
  std::string what;
  try {
    body();
    return;
  } catch (const std::exception& e) {
    what = e.what();
  } catch (...) {
    what = "unknown exception";
  }
  spdlog::error("{} thread failed: {}", thread_name, what);
  try {
    failed(what);
  } catch (...) {
    spdlog::critical("{} thread: its failure could not be handled", thread_name);
  }
}

// Plays a recording's stream `passes` times in a row, from `first` (already open) on, each further
// pass opened afresh and shifted by `pass_ns`, until the end or `stop`. Laser and camera alike.
template <typename Source, typename Item>
void play_passes(std::shared_ptr<Source> first, const std::string& dir, int passes, std::int64_t pass_ns,
                 double speed, const std::function<void(const Item&)>& deliver, const std::atomic<bool>& stop) {
  // Held here, not in a capture, so that a pass's files are closed when the next pass opens its own.
  std::shared_ptr<Source> source = std::move(first);
  for (int pass = 0; pass < passes && !stop; ++pass) {
    if (pass > 0) {
      auto reopened = Source::open(dir);
      if (!reopened) break;
      source = std::make_shared<Source>(std::move(reopened).value());
      source->set_time_offset(pass * pass_ns);
    }
    source->run(speed, deliver, [&] { return !stop.load(); });
  }
}
}  // namespace

Daemon::Daemon(DaemonOptions options, config::Config config) : options_(std::move(options)), config_(std::move(config)) {}

Daemon::~Daemon() {
  if (components_) components_->stop();
}

void Daemon::request_stop() { stop_requested_ = true; }
void Daemon::request_reload() { reload_requested_ = true; }
void Daemon::set_before_cycle_hook(std::function<void()> hook) { before_cycle_ = std::move(hook); }
std::uint64_t Daemon::cycles() const { return cycles_.load(); }

Result<std::unique_ptr<Components>> Daemon::build(const config::Config& config) {
  auto c = std::make_unique<Components>();
  c->config = config;
  c->replay = !options_.replay_directory.empty();
  c->started_mono_ns = monotonic_ns();

  // The camera stage runs when there is a camera (or, on replay, recorded frames) and vision is on.
  const bool camera_configured = config.camera.backend != config::CameraBackend::none;
  const bool replay_frames = c->replay && std::filesystem::exists(std::filesystem::path(options_.replay_directory) / "camera.rec");
  c->replay_frames = replay_frames;
  auto stages = make_detection_stages(config, c->replay ? replay_frames : camera_configured);
  if (!stages) return stages.errors();
  c->set_laser_model(stages->model_path, stages->model_crc32);
  spdlog::info("laser model: {} ({}, crc32 {})", stages->model_path, stages->model_kind, stages->model_crc32);

  auto sender = output::UdpSender::open(wiring::sender_options(config.alarm));
  if (!sender) return error_message("alarm.destinations: " + sender.error().message);
  c->publisher = std::make_unique<output::AlarmPublisher>(config.node.name, std::move(sender).value());
  auto fleet = Components::make_mqtt(config);
  if (!fleet) return error_message(fleet.error().message);
  c->mqtt = std::move(fleet).value();
  c->publisher->set_fleet_output(c->mqtt.get());
  auto stream = Components::make_debug_stream(config);
  if (!stream) return error_message(stream.error().message);
  c->debug_stream = std::move(stream).value();
  c->sink = std::make_unique<AlarmSink>(config, *c->publisher, c->publisher_mutex);
  // A reload may start the debug stream later, so the sink always looks.
  c->sink->set_observer([raw = c.get(), observer = options_.cycle_observer](const ObservedCycle& cycle) {
    if (raw->debug_stream)
      raw->debug_stream->publish({cycle.cycle, cycle.detection, cycle.datagram_seq, cycle.tracking});
    if (observer) observer(cycle);
  });
  // Odometry is a live input: a replay has none recorded, and tracks on replay stay robot-relative.
  if (!c->replay && config.tracking.enabled && !config.tracking.odometry.empty()) {
    auto odometry = OdometryInput::open(config.tracking.odometry);
    if (!odometry) return error_message(odometry.error().message);
    c->odometry = std::move(odometry).value();
    c->sink->set_odometry(c->odometry.get());
  }

  c->frame_gate = stages->frame_gate;
  c->pipeline = std::make_unique<pipeline::Pipeline>(pipeline_options(config, c->replay), std::move(stages->laser),
                                                     std::move(stages->camera), *c->sink);
  if (before_cycle_) c->pipeline->set_before_cycle_hook(before_cycle_);

  if (c->replay) {
    if (auto started = start_replay(*c); !started) return started.errors();
    return c;
  }

  auto recording = open_recording(config);
  if (!recording) return recording.errors();
  c->recording = std::move(recording).value();
  if (camera_configured) {
    auto made = c->make_camera(config, options_);
    if (!made.ok()) return error_message("camera: " + made.error_text());
    c->camera = std::move(made).value();
    c->set_camera_driver_state(SensorState::down, "opening the camera");  // until the first frames arrive
  }
  c->make_laser_driver(config);
  return c;
}

Status Daemon::start_replay(Components& c) {
  auto replay = replay::LaserReplay::open(options_.replay_directory);
  if (!replay) return error_message("--replay: " + replay.error().message);
  const auto interval = static_cast<std::int64_t>(1e9 / c.config.alarm.heartbeat_hz);
  c.sink->set_replay_heartbeat(interval, [raw = &c](std::int64_t recorded_ns, output::HeartbeatMessage& hb) {
    raw->fill_heartbeat(hb, recorded_ns, true);
  });
  c.laser_state = SensorState::ok;
  // Each further pass is shifted to start a second after the previous one ended, laser and
  // camera alike, so that stamps keep increasing and scans still meet their frames.
  std::int64_t pass_ns = 0;
  if (options_.replay_passes > 1) {
    const auto span = recording_span_ns(options_.replay_directory);
    if (!span) return error_message("--replay: " + span.error().message);
    pass_ns = span.value() + 1'000'000'000;
  }
  const auto& dir = options_.replay_directory;
  const auto speed = options_.replay_speed;
  const auto passes = options_.replay_passes;
  if (c.replay_frames) {
    auto frames = replay::CameraReplay::open(dir);
    if (!frames) return error_message("--replay: " + frames.error().message);
    // The first frame's size is judged before anything runs, so that a replay's heartbeats do
    // not depend on how far its readers got; later frames pass the same gate.
    if (auto peek = replay::CameraReplay::open(dir)) {
      if (const Frame* first = peek.value().next_frame()) c.admit_frame(*first);
    }
    c.set_camera_driver_state(SensorState::ok, "replaying the recorded frames");
    c.camera_replay_thread =
        std::thread([raw = &c, speed, passes, pass_ns, dir,
                     first = std::make_shared<replay::CameraReplay>(std::move(frames).value())]() mutable {
          guarded(
              "camera replay",
              [&] {
                play_passes<replay::CameraReplay, Frame>(
                    std::move(first), dir, passes, pass_ns, speed,
                    [raw](const Frame& f) {
                      if (raw->admit_frame(f)) raw->pipeline->offer_frame(f);
                    },
                    raw->replay_stop);
              },
              [&](const std::string& what) {
                raw->set_camera_driver_state(SensorState::down, "replay: " + what);
              });
          // Frames are over: scans that still wait for one go on without.
          raw->pipeline->set_camera_live(false);
        });
  }
  c.replay_thread = std::thread([raw = &c, speed, passes, pass_ns, dir,
                                 first = std::make_shared<replay::LaserReplay>(std::move(replay).value())]() mutable {
    // A failure ends the replay where it happened, like the end of the recording.
    guarded(
        "laser replay",
        [&] {
          play_passes<replay::LaserReplay, Scan>(
              std::move(first), dir, passes, pass_ns, speed, [raw](const Scan& scan) { raw->pipeline->offer_scan(scan); },
              raw->replay_stop);
        },
        [](const std::string&) {});
    raw->pipeline->end_of_input();
    raw->replay_done = true;
  });
  return {};
}

void Daemon::tick(Components& c) {
  const auto now = monotonic_ns();
  if (!c.replay && now >= c.next_heartbeat_mono_ns) {
    c.next_heartbeat_mono_ns = now + static_cast<std::int64_t>(1e9 / c.config.alarm.heartbeat_hz);
    // Filled outside the publisher's lock: the sink on the pipeline thread waits for it only
    // while the datagram is sent.
    c.fill_heartbeat(c.heartbeat, now, false);
    std::unique_lock lock(c.publisher_mutex);
    const auto sent = c.publisher->publish(c.heartbeat);
    lock.unlock();
    if (!sent.ok() && c.heartbeat_not_sent_log.admit(now)) {
      spdlog::error("heartbeat not sent: {}{}", sent.error().message, c.heartbeat_not_sent_log.note());
    }
  }
  // What a reload replaced goes once the pipeline thread has let go of it.
  c.pipeline->release_replaced();
  if (!c.pipeline->update_pending()) c.replaced_odometry.clear();
  const auto stats = c.pipeline->stats();
  cycles_ = stats.cycles;
  std::lock_guard lock(stats_mutex_);
  stats_ = stats;
}

pipeline::PipelineStats Daemon::pipeline_stats() const {
  std::lock_guard lock(stats_mutex_);
  return stats_;
}

int Daemon::run() {
  ServiceNotifier notifier;
  auto built = build(config_);
  if (!built) {
    const std::string error = built.error_text();
    spdlog::critical("cannot start: {}", error);
    notifier.status("cannot start: " + error);
    return 1;
  }
  components_ = std::move(built).value();
  components_->pipeline->start();
  if (components_->mqtt) components_->mqtt->start();
  if (components_->laser) components_->laser->start();
  if (components_->camera) components_->camera->start();
  const auto source = options_.replay_directory.empty() ? "laser " + config_.laser.address.to_string()
                                                        : "replay of " + options_.replay_directory;
  notifier.ready("running; " + source + " (sensors may still be connecting)");
  spdlog::info("ugvwatchd running: {}, alarms to {} destination(s)", source, config_.alarm.destinations.size());

  const auto watchdog = notifier.watchdog_interval();
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);

  while (!stop_requested_) {
    if (options_.handle_signals) {
      timespec timeout{0, std::chrono::nanoseconds(kTick).count()};
      const int sig = sigtimedwait(&signals, nullptr, &timeout);
      if (sig == SIGTERM || sig == SIGINT) {
        spdlog::info("signal {}: stopping", sig);
        break;
      }
      if (sig == SIGHUP) reload_requested_ = true;
    } else {
      std::this_thread::sleep_for(kTick);
    }
    if (reload_requested_.exchange(false)) {
      notifier.reloading("reloading configuration");
      std::string status;
      try {
        status = reload();
      } catch (const std::exception& e) {
        // Parts built for the reload are gone with the exception; whatever was swapped in runs.
        spdlog::error("reload failed: {}", e.what());
        status = "running; reload failed (see the log)";
      }
      notifier.ready(status);
    }
    auto& c = *components_;
    tick(c);
    if (watchdog) {
      const auto now = monotonic_ns();
      if (now >= c.next_watchdog_mono_ns) {
        c.next_watchdog_mono_ns = now + std::chrono::duration_cast<std::chrono::nanoseconds>(*watchdog / 2).count();
        // Only a pipeline thread that went round its loop since the last ping earns the next one.
        const auto ticks = c.pipeline->stats().loop_ticks;
        if (ticks != c.watchdog_ticks_seen) {
          c.watchdog_ticks_seen = ticks;
          notifier.watchdog();
        }
      }
    }
    if (c.replay && c.replay_done) {
      c.pipeline->wait_until_idle();
      break;
    }
  }
  notifier.stopping("stopping");
  const auto t0 = monotonic_ns();
  components_->stop();
  cycles_ = components_->pipeline->stats().cycles;
  spdlog::info("stopped in {} ms after {} cycles", (monotonic_ns() - t0) / 1'000'000, cycles_.load());
  components_.reset();
  return 0;
}

}  // namespace ugvwatch::daemon
