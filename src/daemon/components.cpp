#include "components.hpp"

#include <filesystem>

#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/replay/recorded_camera.hpp"
#include "ugvwatch/vision/frame_size.hpp"
#include "ugvwatch/vision/svm_model.hpp"
#include "ugvwatch/wiring/laser_options.hpp"
#include "ugvwatch/wiring/model_location.hpp"
#include "ugvwatch/wiring/mqtt_options.hpp"
#include "ugvwatch/wiring/sensor_options.hpp"
#include "ugvwatch/wiring/view_options.hpp"
#include "ugvwatch/wiring/vision_options.hpp"
#include "vision_stage.hpp"

namespace ugvwatch::daemon {

namespace {
double rate(std::uint64_t now, std::uint64_t before, std::int64_t dt_ns) {
  return dt_ns > 0 ? static_cast<double>(now - before) * 1e9 / static_cast<double>(dt_ns) : 0.0;
}
}  // namespace

std::string heartbeat_reason(std::string_view reason) {
  constexpr std::size_t kMaxBytes = 120;
  if (reason.size() <= kMaxBytes) return std::string(reason);
  std::size_t end = kMaxBytes;
  while (end > 0 && (static_cast<unsigned char>(reason[end]) & 0xC0) == 0x80) --end;
  return std::string(reason.substr(0, end));
}

pipeline::DecisionSettings decision_settings(const config::Config& c) {
  return {c.fusion.rule,
          c.fusion.threshold,
          c.laser_model.threshold,
          {c.laser_model.keep_threshold, c.laser_model.keep_radius, c.laser_model.keep_seconds},
          c.alarm.zone,
          {c.alarm.confirm_hits, c.alarm.confirm_scans, c.alarm.confirm_radius}};
}

Result<DetectionStages> make_detection_stages(const config::Config& config, bool camera_frames) {
  DetectionStages stages;
  const auto model_search = wiring::locate_laser_model(config.laser_model.path);
  if (!model_search.found) return error_message(model_search.error("laser_model.path"));
  try {
    stages.laser = std::make_unique<laser::LaserDetector>(laser::load_classifier(*model_search.found),
                                                          wiring::segmentation_params(config.segmentation));
  } catch (const std::exception& e) {
    return error_message(std::string("laser_model.path: ") + e.what());
  }
  stages.model_path = model_search.found->string();
  stages.model_kind = laser::classifier_kind(stages.laser->classifier());
  std::vector<std::filesystem::path> model_files{*model_search.found};
  if (const auto* ensemble = std::get_if<laser::Ensemble>(&stages.laser->classifier()))
    for (const auto& m : ensemble->members) model_files.emplace_back(m.file);
  stages.model_crc32 = wiring::files_digest(model_files);

  if (config.vision.enabled && camera_frames) {
    try {
      const cv::Size frame_size(config.camera.width, config.camera.height);
      auto vision_detector = std::make_unique<vision::VisionDetector>(
          vision::CameraModel(config.calibration, frame_size), vision::load_svm_model(config.vision.model),
          wiring::vision_options(config.vision));
      stages.camera = std::make_unique<VisionStage>(std::move(vision_detector), config.calibration,
                                                    std::max(0, config.pipeline.workers - 1));
      stages.frame_gate = FrameSizeGate{frame_size};
    } catch (const std::exception& e) {
      return error_message(std::string("vision: ") + e.what());
    }
  }
  return stages;
}

Result<RecordingParts> open_recording(const config::Config& config) {
  RecordingParts parts;
  if (config.record.directory.empty()) return parts;
  const bool camera_configured = config.camera.backend != config::CameraBackend::none;
  replay::Manifest manifest;
  manifest.node = config.node.name;
  manifest.sources["laser"] = config.laser.address.to_string();
  if (camera_configured) {
    manifest.sources["camera"] = std::string(config::to_string(config.camera.backend)) + " " + config.camera.id;
  }
  replay::RecordingOptions ro;
  ro.camera = camera_configured;
  ro.sync_interval = std::chrono::milliseconds(config.record.fsync_interval_ms);
  auto writer = replay::RecordingWriter::create(config.record.directory, manifest, ro);
  if (!writer) return error_message("record.directory: " + writer.error().message);
  parts.writer = std::make_unique<replay::RecordingWriter>(std::move(writer).value());
  parts.laser = std::make_unique<replay::LaserRecorder>(*parts.writer);
  if (camera_configured) {
    const auto frame_bytes =
        static_cast<std::size_t>(config.camera.width) * static_cast<std::size_t>(config.camera.height);
    parts.camera = std::make_unique<replay::CameraRecorder>(*parts.writer, frame_bytes);
  }
  return parts;
}

void Components::set_camera_driver_state(SensorState state, std::string_view reason) {
  bool live = false;
  {
    std::lock_guard lock(camera_mutex);
    camera_driver_state = state;
    camera_driver_reason = reason;
    live = state == SensorState::ok && camera_refusal.empty();
  }
  pipeline->set_camera_live(live);
}

void Components::set_camera_refusal(std::string refusal) {
  bool live = false;
  {
    std::lock_guard lock(camera_mutex);
    camera_refusal = std::move(refusal);
    live = camera_driver_state == SensorState::ok && camera_refusal.empty();
  }
  // A refused camera is one the scans must not wait for: the laser goes on alone.
  pipeline->set_camera_live(live);
}

bool Components::admit_frame(const Frame& frame) {
  std::unique_lock lock(gate_mutex);
  if (!frame_gate) return true;
  auto& gate = *frame_gate;
  const cv::Size size(frame.width, frame.height);
  if (size == gate.last) return gate.accepted;
  gate.last = size;
  const auto calibration = gate.calibration;
  const auto verdict = vision::judge_frame_size(calibration, size);
  gate.accepted = verdict.accepted();
  lock.unlock();
  if (!verdict.accepted()) {
    spdlog::error("camera refused: {}; running laser-only until it sends frames the calibration fits",
                  verdict.reason);
    set_camera_refusal(verdict.reason);
    return false;
  }
  if (!verdict.scale->identity()) {
    spdlog::warn("camera: frames of {}x{} are {} x the calibration's {}x{}: intrinsics scaled to match", size.width,
                 size.height, verdict.scale->factor(), calibration.width, calibration.height);
  }
  set_camera_refusal("");
  return true;
}

void Components::set_frame_gate(std::optional<FrameSizeGate> gate) {
  {
    std::lock_guard lock(gate_mutex);
    frame_gate = gate;
  }
  // The next frame is judged afresh by the new rule; until then nothing is refused.
  set_camera_refusal("");
}

void Components::set_laser_model(std::string path, std::string crc32) {
  std::lock_guard lock(model_mutex);
  laser_model_path = std::move(path);
  laser_model_crc32 = std::move(crc32);
}

void Components::camera_heartbeat(output::HeartbeatMessage& hb, const pipeline::PipelineStats& s) {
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

void Components::fill_heartbeat(output::HeartbeatMessage& hb, std::int64_t now_ns, bool replay_time) {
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
  {
    std::lock_guard lock(model_mutex);
    hb.laser_model = laser_model_path;
    hb.laser_model_crc32 = laser_model_crc32;
  }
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
  hb.send_errors = std::nullopt;
  if (!replay_time) {
    std::lock_guard lock(publisher_mutex);
    hb.send_errors = publisher->send_errors();
  }
  // The broker's state is the machine's, not the recording's: not in a replay's heartbeats.
  hb.mqtt = std::nullopt;
  hb.mqtt_reason = std::nullopt;
  hb.mqtt_dropped = std::nullopt;
  if (mqtt && !replay_time) {
    const auto status = mqtt->status();
    hb.mqtt = status.connected ? SensorState::ok : SensorState::down;
    if (!status.connected) hb.mqtt_reason = heartbeat_reason(status.reason);
    hb.mqtt_dropped = status.dropped_detections;
  }
  hb.record_errors = std::nullopt;
  if (recording.writer && !replay_time) {
    std::uint64_t lost =
        recording.writer->laser_counters().records_dropped + recording.writer->camera_counters().records_dropped;
    if (recording.laser) lost += recording.laser->counters().queue_overflows;
    if (recording.camera) lost += recording.camera->counters().queue_overflows;
    hb.record_errors = lost;
  }
}

void Components::make_laser_driver(const config::Config& settings) {
  laser = std::make_unique<hokuyo::HokuyoDriver>(
      wiring::laser_driver_options(settings), [this](const Scan& scan) { pipeline->offer_scan(scan); },
      [this](SensorState state, std::string_view reason) {
        {
          std::lock_guard lock(laser_reason_mutex);
          laser_reason = reason;
        }
        laser_state = state;
        spdlog::info("laser {}: {}", to_string(state), reason);
      },
      recording.laser.get());
}

Result<std::unique_ptr<camera::Camera>> Components::make_camera(const config::Config& settings,
                                                                const DaemonOptions& options) {
  camera::CameraCallbacks callbacks;
  callbacks.on_frame = [this](const Frame& frame) {
    // Recorded whatever its size: a recording shows what the camera sent.
    if (recording.camera) recording.camera->on_frame(frame);
    if (admit_frame(frame)) pipeline->offer_frame(frame);
  };
  callbacks.on_state = [this](SensorState state, std::string_view reason) {
    set_camera_driver_state(state, reason);
    spdlog::info("camera {}: {}", to_string(state), reason);
  };
  if (options.camera_factory) return options.camera_factory(std::move(callbacks));
  if (settings.camera.backend == config::CameraBackend::replay) {
    return replay::make_recorded_camera(settings.replay.directory, settings.replay.speed,
                                        std::chrono::milliseconds(settings.camera.stale_timeout_ms),
                                        std::move(callbacks));
  }
  return camera::make_camera(settings.camera, std::move(callbacks));
}

void Components::stop_sensors() {
  // The recorder after the drivers, so that it holds the whole conversation.
  if (laser) laser->stop();
  if (camera) camera->stop();
  if (recording.laser) recording.laser->stop();
  if (recording.camera) recording.camera->stop();
  if (recording.writer) {
    if (const auto st = recording.writer->close(); !st.ok()) spdlog::error("recording: {}", st.error().message);
  }
}

output::Result<std::unique_ptr<mqtt::MqttOutput>> Components::make_mqtt(const config::Config& settings) {
  if (settings.mqtt.url.empty()) return std::unique_ptr<mqtt::MqttOutput>();
  auto options = wiring::mqtt_output_options(settings);
  if (!options) return options.error();
  auto made = mqtt::MqttOutput::create(std::move(options).value());
  if (!made) return made.error();
  return std::move(made).value();
}

output::Result<std::shared_ptr<view::DebugStream>> Components::make_debug_stream(
    const config::Config& settings) {
  if (settings.view.stream.empty()) return std::shared_ptr<view::DebugStream>();
  auto made = view::DebugStream::open(wiring::debug_stream_options(settings));
  if (!made) return made.error();
  spdlog::info("view: debug stream to {} (ugvwatch view --stream {})", settings.view.stream,
               settings.view.stream);
  return std::shared_ptr<view::DebugStream>(std::move(made).value());
}

void Components::replace_mqtt(std::unique_ptr<mqtt::MqttOutput> next) {
  {
    std::lock_guard lock(publisher_mutex);
    publisher->set_fleet_output(nullptr);
  }
  // The old client goes first: both use the node name as client id, and a broker lets one in.
  if (mqtt) mqtt->stop();
  mqtt = std::move(next);
  if (!mqtt) return;
  mqtt->start();
  std::lock_guard lock(publisher_mutex);
  publisher->set_fleet_output(mqtt.get());
}

void Components::stop() {
  replay_stop = true;
  if (replay_thread.joinable()) replay_thread.join();
  if (camera_replay_thread.joinable()) camera_replay_thread.join();
  stop_sensors();
  if (pipeline) pipeline->stop();
  // After the pipeline: its last detections are queued before "offline" is published.
  if (mqtt) {
    {
      std::lock_guard lock(publisher_mutex);
      publisher->set_fleet_output(nullptr);
    }
    mqtt->stop();
  }
}

}  // namespace ugvwatch::daemon
