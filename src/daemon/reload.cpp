// SIGHUP: the configuration file is read again and each change applied by its scope
// (docs/configuration.md, "Reload"). Every new part is built before anything is replaced, so a
// reload that cannot be applied leaves the daemon exactly as it was. Detection, fusion, alarm and
// output settings are swapped in between two cycles, without a pause; a sensor or the recorder is
// restarted alone, the old one stopped before the new one starts (a Hokuyo serves one client and
// a recording has one writer).
#include <algorithm>

#include "components.hpp"
#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/config/changes.hpp"
#include "ugvwatch/config/load.hpp"
#include "ugvwatch/daemon/daemon.hpp"
#include "ugvwatch/wiring/alarm_options.hpp"

namespace ugvwatch::daemon {

namespace {

using config::ReloadScope;

bool changed(const config::ConfigChanges& changes, std::string_view key) {
  return std::any_of(changes.changes.begin(), changes.changes.end(),
                     [key](const config::SettingChange& c) { return c.key == key; });
}

bool changed_in(const config::ConfigChanges& changes, std::string_view section) {
  return std::any_of(changes.changes.begin(), changes.changes.end(), [section](const config::SettingChange& c) {
    return c.key.size() > section.size() && c.key.compare(0, section.size(), section) == 0 &&
           c.key[section.size()] == '.';
  });
}

// Settings that cannot change while the process runs keep their running values.
void keep_process_settings(const config::Config& running, config::Config& next,
                           const config::ConfigChanges& changes) {
  for (const auto& ch : changes.changes) {
    if (ch.scope != ReloadScope::process) continue;
    spdlog::warn("reload: {} cannot change while ugvwatchd runs; it stays {} until ugvwatchd is restarted", ch.key,
                 ch.old_value);
  }
  next.pipeline = running.pipeline;
  next.replay = running.replay;
}

// Which parts a set of changes makes new.
struct ReloadPlan {
  bool recording = false;
  bool laser = false;
  bool camera = false;
  bool stages = false;
  bool output = false;
  bool mqtt = false;  // the MQTT client restarts (its settings, or the node name in its topics)
  bool debug_stream = false;
  bool odometry = false;
  bool tracking = false;  // the tracks start afresh
  bool log_level = false;
};

ReloadPlan plan_reload(const config::ConfigChanges& changes, bool replay) {
  ReloadPlan plan;
  const bool live_sensors = !replay;
  // The recorder's restart takes the sensors along: a new recording starts with a sensor's
  // handshake, and the drivers feed the recorders they were made with.
  plan.recording = live_sensors && changes.affects(ReloadScope::recorder);
  plan.laser = live_sensors && (plan.recording || changes.affects(ReloadScope::laser_driver));
  plan.camera = live_sensors && (plan.recording || changes.affects(ReloadScope::camera_driver));
  // A camera of another size or backend needs a vision stage made for it.
  plan.stages = changes.affects(ReloadScope::detectors) || changes.affects(ReloadScope::camera_driver);
  plan.output = changes.affects(ReloadScope::output);
  plan.mqtt = changes.affects(ReloadScope::mqtt_client) || changed(changes, "node.name");
  plan.debug_stream = changed_in(changes, "view");
  plan.odometry = live_sensors && (changed(changes, "tracking.enabled") || changed(changes, "tracking.odometry"));
  plan.tracking = changed_in(changes, "tracking");
  plan.log_level = changed(changes, "node.log_level");
  if (replay && (changes.affects(ReloadScope::recorder) || changes.affects(ReloadScope::laser_driver) ||
                 changes.affects(ReloadScope::camera_driver))) {
    spdlog::info("reload: the sensor and recorder settings are not used on replay");
  }
  return plan;
}

// The parts a reload builds before it replaces anything.
struct NewParts {
  std::optional<DetectionStages> stages;
  std::unique_ptr<output::UdpSender> sender;
  std::unique_ptr<mqtt::MqttOutput> mqtt;
  std::shared_ptr<view::DebugStream> debug_stream;
  std::unique_ptr<OdometryInput> odometry;
  std::optional<RecordingParts> recording;
  std::unique_ptr<camera::Camera> camera;
};

// Builds what `plan` needs into `parts`, or says why it could not.
Status build_parts(Components& c, const config::Config& next, const ReloadPlan& plan,
                   const DaemonOptions& options, NewParts& parts) {
  if (plan.stages) {
    const bool camera_frames = c.replay ? c.replay_frames : next.camera.backend != config::CameraBackend::none;
    auto stages = make_detection_stages(next, camera_frames);
    if (!stages) return stages.errors();
    parts.stages = std::move(stages).value();
  }
  if (plan.output) {
    auto opened = output::UdpSender::open(wiring::sender_options(next.alarm));
    if (!opened) return error_message("alarm.destinations: " + opened.error().message);
    parts.sender = std::move(opened).value();
  }
  if (plan.mqtt) {
    auto made = Components::make_mqtt(next);
    if (!made) return error_message(made.error().message);
    parts.mqtt = std::move(made).value();
  }
  if (plan.debug_stream) {
    auto made = Components::make_debug_stream(next);
    if (!made) return error_message(made.error().message);
    parts.debug_stream = std::move(made).value();
  }
  if (plan.odometry && next.tracking.enabled && !next.tracking.odometry.empty()) {
    auto opened = OdometryInput::open(next.tracking.odometry);
    if (!opened) return error_message(opened.error().message);
    parts.odometry = std::move(opened).value();
  }
  if (plan.recording) {
    auto recording = open_recording(next);
    if (!recording) return recording.errors();
    parts.recording = std::move(recording).value();
  }
  if (plan.camera && next.camera.backend != config::CameraBackend::none) {
    auto made = c.make_camera(next, options);
    if (!made.ok()) return error_message("camera: " + made.error_text());
    parts.camera = std::move(made).value();
  }
  return {};
}

// What needs no pause: the output under its lock, and the detection settings and stages, the
// sink's settings and the odometry, which the pipeline thread takes between two cycles.
void swap_between_cycles(Components& c, const config::Config& next, const ReloadPlan& plan, NewParts& parts) {
  if (parts.sender) {
    std::unique_ptr<output::UdpSender> replaced;
    std::lock_guard lock(c.publisher_mutex);
    replaced = c.publisher->replace_sender(next.node.name, std::move(parts.sender));
  }
  pipeline::StageUpdate update;
  update.decision = decision_settings(next);
  OdometryInput* odometry = parts.odometry.get();
  if (plan.odometry) {
    // Kept until the sink has let go of it (Daemon::tick).
    if (c.odometry) c.replaced_odometry.push_back(std::move(c.odometry));
    c.odometry = std::move(parts.odometry);
  }
  std::optional<std::pair<std::string, std::string>> model;
  if (parts.stages) {
    update.laser = std::move(parts.stages->laser);
    update.replace_camera = true;
    update.camera = std::move(parts.stages->camera);
    c.set_frame_gate(parts.stages->frame_gate);
    model.emplace(parts.stages->model_path, parts.stages->model_crc32);
    spdlog::info("laser model: {} (crc32 {})", model->first, model->second);
  }
  // The old debug stream goes on the pipeline thread, the one that sends on it.
  update.also = [raw = &c, next, plan, odometry, model, stream = std::move(parts.debug_stream)] {
    if (plan.debug_stream) raw->debug_stream = stream;
    raw->sink->apply(next, plan.tracking);
    if (plan.odometry) raw->sink->set_odometry(odometry);
    // With the stages it describes, so that no heartbeat names a model the cycles do not use.
    if (model) raw->set_laser_model(model->first, model->second);
  };
  c.pipeline->update_between_cycles(std::move(update));
}

// The sensors and the recorder whose settings changed: the old stop, then the new start.
void restart_sensors(Components& c, const config::Config& next, const ReloadPlan& plan, NewParts& parts) {
  if (!plan.laser && !plan.camera) return;
  if (plan.laser && c.laser) c.laser->stop();
  if (plan.camera) {
    if (c.camera) c.camera->stop();
    c.camera.reset();
  }
  if (plan.recording) {
    if (c.recording.laser) c.recording.laser->stop();
    if (c.recording.camera) c.recording.camera->stop();
    if (c.recording.writer) {
      if (const auto st = c.recording.writer->close(); !st.ok()) spdlog::error("recording: {}", st.error().message);
    }
    c.recording = std::move(*parts.recording);
  }
  if (plan.laser) {
    c.laser.reset();
    c.make_laser_driver(next);
    c.laser->start();
  }
  if (plan.camera) {
    c.camera = std::move(parts.camera);
    if (c.camera) {
      c.set_camera_driver_state(SensorState::down, "opening the camera");
      c.camera->start();
    } else {
      c.set_camera_driver_state(SensorState::off, "no camera configured");
    }
  }
}

}  // namespace

std::string Daemon::reload() {
  if (options_.config_file.empty()) {
    spdlog::warn("SIGHUP: no --config file to reload; keeping the running configuration");
    return "running; no configuration file to reload";
  }
  auto loaded = config::load_config(options_.config_file, options_.overrides);
  if (!loaded) {
    for (const auto& e : loaded.errors()) spdlog::error("reload rejected: {}", e.to_string());
    spdlog::error("reload rejected: keeping the running configuration");
    return "running; reload rejected (see the log)";
  }
  auto next = std::move(loaded).value();
  auto& c = *components_;
  const auto changes = config::compare_configs(config_, next);
  if (changes.empty()) {
    spdlog::info("SIGHUP: configuration unchanged");
    return "running; configuration unchanged";
  }
  for (const auto& ch : changes.changes) {
    spdlog::info("reload: {} {} -> {} ({})", ch.key, ch.old_value, ch.new_value, config::to_string(ch.scope));
  }
  keep_process_settings(config_, next, changes);
  const auto plan = plan_reload(changes, c.replay);

  NewParts parts;
  if (const auto built = build_parts(c, next, plan, options_, parts); !built) {
    const std::string error = built.error_text();
    spdlog::error("reload failed: {}; the running configuration stays", error);
    return "running; reload failed: " + heartbeat_reason(error);
  }
  if (plan.log_level) {
    if (!options_.log_level.empty()) {
      spdlog::info("reload: node.log_level stays {}, as --log-level says", options_.log_level);
    } else {
      configure_logging(next.node.log_level);
    }
  }
  swap_between_cycles(c, next, plan, parts);
  // The MQTT client alone: the UDP output and the pipeline go on while it reconnects.
  if (plan.mqtt) c.replace_mqtt(std::move(parts.mqtt));
  restart_sensors(c, next, plan, parts);

  config_ = next;
  c.config = std::move(next);
  spdlog::info("reload: {} setting(s) applied", changes.changes.size());
  return "running; configuration reloaded";
}

}  // namespace ugvwatch::daemon
