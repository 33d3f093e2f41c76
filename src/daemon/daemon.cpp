#include "ugvwatch/daemon/daemon.hpp"

#include <csignal>
#include <mutex>
#include <thread>

#include "alarm_sink.hpp"
#include "odometry_input.hpp"
#include "vision_stage.hpp"
#include "ugvwatch/camera/camera.hpp"
#include "ugvwatch/camera/camera_recorder.hpp"
#include "ugvwatch/camera/camera_replay.hpp"
#include "ugvwatch/vision/frame_size.hpp"
#include "ugvwatch/vision/svm_model.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/common/repeat_limiter.hpp"
#include "ugvwatch/config/changes.hpp"
#include "ugvwatch/config/load.hpp"
#include "ugvwatch/daemon/service_notifier.hpp"
#include "ugvwatch/hokuyo/hokuyo_driver.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/output/alarm_publisher.hpp"
#include "ugvwatch/output/udp_sender.hpp"
#include "ugvwatch/pipeline/pipeline.hpp"
#include "ugvwatch/replay/laser_recorder.hpp"
#include "ugvwatch/replay/laser_replay.hpp"
#include "ugvwatch/replay/recording_reader.hpp"
#include "ugvwatch/replay/recording_writer.hpp"
#include "ugvwatch/wiring/laser_options.hpp"
#include "ugvwatch/wiring/model_location.hpp"
#include "ugvwatch/wiring/sensor_options.hpp"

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
  o.fusion_rule = c.fusion.rule;
  o.threshold = c.fusion.threshold;
  o.laser_threshold = c.laser_model.threshold;
  o.zone = c.alarm.zone;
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

// Rates over the interval between two heartbeats.
struct RateSample {
  std::int64_t time_ns = 0;
  std::uint64_t scans = 0;
  std::uint64_t frames = 0;
  std::uint64_t cycles = 0;
};
double rate(std::uint64_t now, std::uint64_t before, std::int64_t dt_ns) {
  return dt_ns > 0 ? static_cast<double>(now - before) * 1e9 / static_cast<double>(dt_ns) : 0.0;
}

// A reason as the heartbeat carries it: short enough that the datagram stays within its limit
// even with every byte escaped, cut on a UTF-8 character boundary.
std::string heartbeat_reason(std::string_view reason) {
  constexpr std::size_t kMaxBytes = 120;
  if (reason.size() <= kMaxBytes) return std::string(reason);
  std::size_t end = kMaxBytes;
  while (end > 0 && (static_cast<unsigned char>(reason[end]) & 0xC0) == 0x80) --end;
  return std::string(reason.substr(0, end));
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
}  // namespace

struct Daemon::Components {
  config::Config config;
  bool replay = false;

  std::unique_ptr<OdometryInput> odometry;  // before the sink, which reads it, so it is destroyed after
  std::mutex publisher_mutex;
  std::unique_ptr<output::AlarmPublisher> publisher;
  RepeatLimiter heartbeat_not_sent_log;  // docs/reliability.md, "Logs"
  std::unique_ptr<AlarmSink> sink;
  std::unique_ptr<pipeline::Pipeline> pipeline;

  std::optional<replay::RecordingWriter> recording;
  std::unique_ptr<replay::LaserRecorder> recorder;
  std::unique_ptr<camera::CameraRecorder> camera_recorder;
  std::unique_ptr<hokuyo::HokuyoDriver> laser;
  std::unique_ptr<camera::Camera> camera;

  std::thread replay_thread;
  std::thread camera_replay_thread;
  std::atomic<bool> replay_stop{false};
  std::atomic<bool> replay_done{false};

  std::atomic<SensorState> laser_state{SensorState::down};
  // Written by the laser driver's thread on a change, read for the heartbeat.
  std::mutex laser_reason_mutex;
  std::string laser_reason = "connecting";
  std::string laser_model_path;
  std::string laser_model_crc32;

  // The camera's state as the heartbeat tells it: the driver's own, unless its frames are of a
  // size the frame size rule refuses (docs/cameras.md), which makes it "down" with that reason.
  mutable std::mutex camera_mutex;
  SensorState camera_driver_state = SensorState::off;  // guarded by camera_mutex
  std::string camera_driver_reason;                    // guarded by camera_mutex
  std::string camera_refusal;                          // guarded by camera_mutex; "" = none
  std::uint64_t vision_errors_seen = 0;                // heartbeat side only

  // The frame size rule at the door of the pipeline; used by the one thread that produces frames
  // (the camera driver's, or the camera replay's). Unset without a vision stage: then the size
  // of a frame matters to nothing.
  struct FrameSizeGate {
    cv::Size calibration;
    cv::Size last{0, 0};
    bool accepted = true;
  };
  std::optional<FrameSizeGate> frame_gate;

  void set_camera_driver_state(SensorState state, std::string_view reason) {
    bool live = false;
    {
      std::lock_guard lock(camera_mutex);
      camera_driver_state = state;
      camera_driver_reason = reason;
      live = state == SensorState::ok && camera_refusal.empty();
    }
    pipeline->set_camera_live(live);
  }

  void set_camera_refusal(std::string refusal) {
    bool live = false;
    {
      std::lock_guard lock(camera_mutex);
      camera_refusal = std::move(refusal);
      live = camera_driver_state == SensorState::ok && camera_refusal.empty();
    }
    // A refused camera is one the scans must not wait for: the laser goes on alone.
    pipeline->set_camera_live(live);
  }

  // Whether a frame may go to the pipeline; judges each new size once (docs/cameras.md).
  bool admit_frame(const Frame& frame) {
    if (!frame_gate) return true;
    auto& gate = *frame_gate;
    const cv::Size size(frame.width, frame.height);
    if (size == gate.last) return gate.accepted;
    gate.last = size;
    const auto verdict = vision::judge_frame_size(gate.calibration, size);
    gate.accepted = verdict.accepted();
    if (!gate.accepted) {
      spdlog::error("camera refused: {}; running laser-only until it sends frames the calibration fits",
                    verdict.reason);
      set_camera_refusal(verdict.reason);
      return false;
    }
    if (!verdict.scale->identity()) {
      spdlog::warn("camera: frames of {}x{} are {} x the calibration's {}x{}: intrinsics scaled to match",
                   size.width, size.height, verdict.scale->factor(), gate.calibration.width,
                   gate.calibration.height);
    }
    set_camera_refusal("");
    return true;
  }

  // The heartbeat's camera and camera_reason.
  void camera_heartbeat(output::HeartbeatMessage& hb, const pipeline::PipelineStats& s) {
    std::lock_guard lock(camera_mutex);
    hb.camera = camera_driver_state;
    std::string reason = camera_driver_reason;
    if (camera_driver_state == SensorState::ok && !camera_refusal.empty()) {
      hb.camera = SensorState::down;
      reason = camera_refusal;
    } else if (camera_driver_state == SensorState::ok && s.vision_errors > vision_errors_seen) {
      // Frames come, but the vision stage failed on them since the last heartbeat.
      hb.camera = SensorState::down;
      reason = fmt::format("vision failed in {} cycle(s): {}", s.vision_errors - vision_errors_seen,
                           pipeline->last_vision_error());
    }
    vision_errors_seen = s.vision_errors;
    hb.camera_reason = std::nullopt;
    if (hb.camera != SensorState::ok && hb.camera != SensorState::off && !reason.empty())
      hb.camera_reason = heartbeat_reason(reason);
  }

  std::int64_t started_mono_ns = monotonic_ns();
  std::int64_t next_heartbeat_mono_ns = 0;
  RateSample last_rates;
  output::HeartbeatMessage heartbeat;

  std::uint64_t watchdog_ticks_seen = 0;
  std::int64_t next_watchdog_mono_ns = 0;

  void fill_heartbeat(output::HeartbeatMessage& hb, std::int64_t now_ns, bool replay_time) {
    const auto s = pipeline->stats();
    // On replay, what was offered depends on how far ahead the reader ran: count what was processed.
    const RateSample sample = replay_time ? RateSample{now_ns, s.cycles, s.paired, s.cycles}
                                          : RateSample{now_ns, s.scans_in, s.frames_in, s.cycles};
    const auto dt = sample.time_ns - last_rates.time_ns;
    hb.laser = laser_state.load();
    camera_heartbeat(hb, s);
    hb.laser_reason = std::nullopt;
    if (hb.laser != SensorState::ok) {
      std::lock_guard lock(laser_reason_mutex);
      hb.laser_reason = heartbeat_reason(laser_reason);
    }
    hb.laser_model = laser_model_path;
    hb.laser_model_crc32 = laser_model_crc32;
    hb.scans_hz = last_rates.time_ns ? rate(sample.scans, last_rates.scans, dt) : 0.0;
    hb.frames_hz = last_rates.time_ns ? rate(sample.frames, last_rates.frames, dt) : 0.0;
    hb.cycles_hz = last_rates.time_ns ? rate(sample.cycles, last_rates.cycles, dt) : 0.0;
    last_rates = sample;
    const auto driver_drops = laser ? laser->counters().dropped_scans : 0;
    hb.dropped_scans = s.scans_dropped + s.scans_shed + driver_drops;
    hb.dropped_frames = s.frames_dropped + (camera ? camera->counters().dropped_frames : 0);
    hb.latency_ms_p99 = s.latency_ms_p99;
    hb.shedding = s.shedding;
    // On replay the heartbeat must not depend on how fast the machine replays.
    hb.uptime_s = replay_time ? std::nullopt
                              : std::optional<double>(static_cast<double>(monotonic_ns() - started_mono_ns) / 1e9);
    hb.send_errors = replay_time ? std::nullopt : std::optional<std::uint64_t>(publisher->sender().total_errors());
    hb.record_errors = std::nullopt;
    if (recording && !replay_time) {
      std::uint64_t lost = recording->laser_counters().records_dropped + recording->camera_counters().records_dropped;
      if (recorder) lost += recorder->counters().queue_overflows;
      if (camera_recorder) lost += camera_recorder->counters().queue_overflows;
      hb.record_errors = lost;
    }
  }

  void stop() {
    // Producers first, so that nothing is offered to a stopped pipeline; the recorder after the
    // driver, so that it holds the whole conversation; the output last.
    replay_stop = true;
    if (replay_thread.joinable()) replay_thread.join();
    if (camera_replay_thread.joinable()) camera_replay_thread.join();
    if (laser) laser->stop();
    if (camera) camera->stop();
    if (recorder) recorder->stop();
    if (camera_recorder) camera_recorder->stop();
    if (recording) {
      if (const auto st = recording->close(); !st.ok()) spdlog::error("recording: {}", st.error().message);
    }
    if (pipeline) pipeline->stop();
  }
};

Daemon::Daemon(DaemonOptions options, config::Config config) : options_(std::move(options)), config_(std::move(config)) {}

Daemon::~Daemon() {
  if (components_) components_->stop();
}

void Daemon::request_stop() { stop_requested_ = true; }
void Daemon::request_reload() { reload_requested_ = true; }
void Daemon::set_before_cycle_hook(std::function<void()> hook) { before_cycle_ = std::move(hook); }
std::uint64_t Daemon::cycles() const { return cycles_.load(); }

std::unique_ptr<Daemon::Components> Daemon::build(const config::Config& config, std::string& error) {
  auto c = std::make_unique<Components>();
  c->config = config;
  c->replay = !options_.replay_directory.empty();

  const auto model_search = wiring::locate_laser_model(config.laser_model.path);
  if (!model_search.found) {
    error = model_search.error("laser_model.path");
    return nullptr;
  }
  std::unique_ptr<laser::LaserDetector> detector;
  try {
    detector = std::make_unique<laser::LaserDetector>(laser::load_model(*model_search.found),
                                                      wiring::segmentation_params(config.segmentation));
  } catch (const std::exception& e) {
    error = std::string("laser_model.path: ") + e.what();
    return nullptr;
  }
  c->laser_model_path = model_search.found->string();
  c->laser_model_crc32 = wiring::file_digest(*model_search.found);
  spdlog::info("laser model: {} (crc32 {})", c->laser_model_path, c->laser_model_crc32);

  auto sender = output::UdpSender::open(output::sender_options(config.alarm));
  if (!sender) {
    error = "alarm.destinations: " + sender.error().message;
    return nullptr;
  }
  c->publisher = std::make_unique<output::AlarmPublisher>(config.node.name, std::move(sender).value());
  c->sink = std::make_unique<AlarmSink>(config, *c->publisher, c->publisher_mutex);
  // Odometry is a live input: a replay has none recorded, and tracks on replay stay robot-relative.
  if (!c->replay && config.tracking.enabled && !config.tracking.odometry.empty()) {
    auto odometry = OdometryInput::open(config.tracking.odometry);
    if (!odometry) {
      error = odometry.error().message;
      return nullptr;
    }
    c->odometry = std::move(odometry).value();
    c->sink->set_odometry(c->odometry.get());
  }

  // The camera stage runs when there is a camera (or, on replay, recorded frames) and vision is on.
  const bool camera_configured = config.camera.backend != config::CameraBackend::none;
  const bool replay_frames = c->replay && std::filesystem::exists(std::filesystem::path(options_.replay_directory) / "camera.rec");
  std::unique_ptr<pipeline::CameraStage> vision_stage;
  if (config.vision.enabled && (c->replay ? replay_frames : camera_configured)) {
    try {
      auto vision_detector = std::make_unique<vision::VisionDetector>(
          vision::CameraModel(config.calibration, cv::Size(config.camera.width, config.camera.height)),
          vision::load_svm_model(config.vision.model), vision::VisionOptions::from_settings(config.vision));
      vision_stage = std::make_unique<VisionStage>(std::move(vision_detector), config.calibration,
                                                   std::max(0, config.pipeline.workers - 1));
      c->frame_gate = Components::FrameSizeGate{cv::Size(config.camera.width, config.camera.height)};
    } catch (const std::exception& e) {
      error = std::string("vision: ") + e.what();
      return nullptr;
    }
  }
  c->pipeline = std::make_unique<pipeline::Pipeline>(pipeline_options(config, c->replay), std::move(detector),
                                                     std::move(vision_stage), *c->sink);
  if (before_cycle_) c->pipeline->set_before_cycle_hook(before_cycle_);

  if (c->replay) {
    auto replay = replay::LaserReplay::open(options_.replay_directory);
    if (!replay) {
      error = "--replay: " + replay.error().message;
      return nullptr;
    }
    const auto interval = static_cast<std::int64_t>(1e9 / config.alarm.heartbeat_hz);
    c->sink->set_replay_heartbeat(interval, [raw = c.get()](std::int64_t recorded_ns, output::HeartbeatMessage& hb) {
      raw->fill_heartbeat(hb, recorded_ns, true);
    });
    c->laser_state = SensorState::ok;
    // Each further pass is shifted to start a second after the previous one ended, laser and
    // camera alike, so that stamps keep increasing and scans still meet their frames.
    std::int64_t pass_ns = 0;
    if (options_.replay_passes > 1) {
      const auto span = recording_span_ns(options_.replay_directory);
      if (!span) {
        error = "--replay: " + span.error().message;
        return nullptr;
      }
      pass_ns = span.value() + 1'000'000'000;
    }
    if (replay_frames) {
      auto frames = camera::CameraReplay::open(options_.replay_directory);
      if (!frames) {
        error = "--replay: " + frames.error().message;
        return nullptr;
      }
      // The first frame's size is judged before anything runs, so that a replay's heartbeats do
      // not depend on how far its readers got; later frames pass the same gate.
      if (c->frame_gate) {
        if (auto peek = camera::CameraReplay::open(options_.replay_directory)) {
          if (const Frame* first = peek.value().next_frame()) c->admit_frame(*first);
        }
      }
      c->set_camera_driver_state(SensorState::ok, "replaying the recorded frames");
      c->camera_replay_thread = std::thread([raw = c.get(), speed = options_.replay_speed, passes = options_.replay_passes,
                                             pass_ns, dir = options_.replay_directory,
                                             first = std::make_shared<camera::CameraReplay>(std::move(frames).value())]() mutable {
        guarded(
            "camera replay",
            [&] {
              // Taken out of the capture, so that a pass's files are closed when the next pass opens its own.
              std::shared_ptr<camera::CameraReplay> source = std::move(first);
              for (int pass = 0; pass < passes && !raw->replay_stop; ++pass) {
                if (pass > 0) {
                  auto reopened = camera::CameraReplay::open(dir);
                  if (!reopened) break;
                  source = std::make_shared<camera::CameraReplay>(std::move(reopened).value());
                  source->set_time_offset(pass * pass_ns);
                }
                source->run(
                    speed, [&](const Frame& f) {
                      if (raw->admit_frame(f)) raw->pipeline->offer_frame(f);
                    },
                    [&] { return !raw->replay_stop.load(); });
              }
            },
            [&](const std::string& what) { raw->set_camera_driver_state(SensorState::down, "replay: " + what); });
        // Frames are over: scans that still wait for one go on without.
        raw->pipeline->set_camera_live(false);
      });
    }
    c->replay_thread = std::thread([raw = c.get(), speed = options_.replay_speed, passes = options_.replay_passes,
                                    pass_ns, dir = options_.replay_directory,
                                    first = std::make_shared<replay::LaserReplay>(std::move(replay).value())]() mutable {
      // A failure ends the replay where it happened, like the end of the recording.
      guarded(
          "laser replay",
          [&] {
            std::shared_ptr<replay::LaserReplay> source = std::move(first);
            for (int pass = 0; pass < passes && !raw->replay_stop; ++pass) {
              if (pass > 0) {
                auto reopened = replay::LaserReplay::open(dir);
                if (!reopened) break;
                source = std::make_shared<replay::LaserReplay>(std::move(reopened).value());
                source->set_time_offset(pass * pass_ns);
              }
              source->run(
                  speed, [&](const Scan& scan) { raw->pipeline->offer_scan(scan); },
                  [&] { return !raw->replay_stop.load(); });
            }
          },
          [](const std::string&) {});
      raw->pipeline->end_of_input();
      raw->replay_done = true;
    });
    return c;
  }

  if (!config.record.directory.empty()) {
    replay::Manifest manifest;
    manifest.node = config.node.name;
    manifest.sources["laser"] = config.laser.address.to_string();
    if (camera_configured) manifest.sources["camera"] = std::string(config::to_string(config.camera.backend)) + " " + config.camera.id;
    replay::RecordingOptions ro;
    ro.camera = camera_configured;
    ro.sync_interval = std::chrono::milliseconds(config.record.fsync_interval_ms);
    auto writer = replay::RecordingWriter::create(config.record.directory, manifest, ro);
    if (!writer) {
      error = "record.directory: " + writer.error().message;
      return nullptr;
    }
    c->recording.emplace(std::move(writer).value());
    c->recorder = std::make_unique<replay::LaserRecorder>(*c->recording);
    if (camera_configured) {
      const auto frame_bytes = static_cast<std::size_t>(config.camera.width) * static_cast<std::size_t>(config.camera.height);
      c->camera_recorder = std::make_unique<camera::CameraRecorder>(*c->recording, frame_bytes);
    }
  }
  if (camera_configured) {
    camera::CameraCallbacks callbacks;
    callbacks.on_frame = [raw = c.get()](const Frame& frame) {
      // Recorded whatever its size: a recording shows what the camera sent.
      if (raw->camera_recorder) raw->camera_recorder->on_frame(frame);
      if (raw->admit_frame(frame)) raw->pipeline->offer_frame(frame);
    };
    callbacks.on_state = [raw = c.get()](SensorState state, std::string_view reason) {
      raw->set_camera_driver_state(state, reason);
      spdlog::info("camera {}: {}", to_string(state), reason);
    };
    if (options_.camera_factory) {
      c->camera = options_.camera_factory(std::move(callbacks));
    } else {
      auto made = camera::make_camera(config.camera, std::move(callbacks));
      if (!made.ok()) {
        error = "camera: " + made.error;
        return nullptr;
      }
      c->camera = std::move(made.camera);
    }
    c->set_camera_driver_state(SensorState::down, "opening the camera");  // until the first frames arrive
  }
  c->laser = std::make_unique<hokuyo::HokuyoDriver>(
      wiring::laser_driver_options(config), [raw = c.get()](const Scan& scan) { raw->pipeline->offer_scan(scan); },
      [raw = c.get()](SensorState state, std::string_view reason) {
        {
          std::lock_guard lock(raw->laser_reason_mutex);
          raw->laser_reason = reason;
        }
        raw->laser_state = state;
        spdlog::info("laser {}: {}", to_string(state), reason);
      },
      c->recorder.get());
  return c;
}

void Daemon::tick(Components& c) {
  const auto now = monotonic_ns();
  if (!c.replay && now >= c.next_heartbeat_mono_ns) {
    c.next_heartbeat_mono_ns = now + static_cast<std::int64_t>(1e9 / c.config.alarm.heartbeat_hz);
    std::lock_guard lock(c.publisher_mutex);
    c.fill_heartbeat(c.heartbeat, now, false);
    const auto sent = c.publisher->publish(c.heartbeat);
    if (!sent.ok() && c.heartbeat_not_sent_log.admit(now)) {
      spdlog::error("heartbeat not sent: {}{}", sent.error().message, c.heartbeat_not_sent_log.note());
    }
  }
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
  std::string error;
  components_ = build(config_, error);
  if (!components_) {
    spdlog::critical("cannot start: {}", error);
    notifier.status("cannot start: " + error);
    return 1;
  }
  components_->pipeline->start();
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
      reload();
      notifier.ready(components_ ? "running; configuration reloaded" : "stopped: reload failed");
      if (!components_) return 1;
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

void Daemon::reload() {
  if (options_.config_file.empty()) {
    spdlog::warn("SIGHUP: no --config file to reload; keeping the running configuration");
    return;
  }
  auto loaded = config::load_config(options_.config_file, options_.overrides);
  if (!loaded) {
    for (const auto& e : loaded.errors()) spdlog::error("reload rejected: {}", e.to_string());
    spdlog::error("reload rejected: keeping the running configuration");
    return;
  }
  const auto changes = config::compare_configs(config_, loaded.value());
  if (changes.changes.empty()) {
    spdlog::info("SIGHUP: configuration unchanged");
    return;
  }
  for (const auto& ch : changes.changes) {
    spdlog::info("reload: {} {} -> {} ({})", ch.key, ch.old_value, ch.new_value, config::to_string(ch.scope));
  }
  // The old parts stop first: the sensor serves one client and a recording has one writer. If the
  // new configuration cannot start, the previous one is started again.
  std::string error;
  components_->stop();
  auto next = build(loaded.value(), error);
  if (!next) {
    spdlog::error("reload failed ({}); restarting with the previous configuration", error);
    next = build(config_, error);
    if (!next) {
      spdlog::critical("cannot restart: {}", error);
      components_.reset();
      return;
    }
  } else {
    config_ = loaded.value();
  }
  components_ = std::move(next);
  components_->pipeline->start();
  if (components_->laser) components_->laser->start();
  if (components_->camera) components_->camera->start();
}

}  // namespace ugvwatch::daemon
