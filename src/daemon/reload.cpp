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

namespace ugvwatch::daemon {

namespace {

using config::ReloadScope;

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

  // What has to be new. The recorder's restart takes the sensors along: a new recording starts
  // with a sensor's handshake, and the drivers feed the recorders they were made with.
  const bool live_sensors = !c.replay;
  const bool new_recording = live_sensors && changes.affects(ReloadScope::recorder);
  const bool new_laser = live_sensors && (new_recording || changes.affects(ReloadScope::laser_driver));
  const bool new_camera = live_sensors && (new_recording || changes.affects(ReloadScope::camera_driver));
  // A camera of another size or backend needs a vision stage made for it.
  const bool new_stages = changes.affects(ReloadScope::detectors) || changes.affects(ReloadScope::camera_driver);
  const bool new_output = changes.affects(ReloadScope::output);
  const bool new_odometry =
      live_sensors && (changed(changes, "tracking.enabled") || changed(changes, "tracking.odometry"));
  if (c.replay && (changes.affects(ReloadScope::recorder) || changes.affects(ReloadScope::laser_driver) ||
                   changes.affects(ReloadScope::camera_driver))) {
    spdlog::info("reload: the sensor and recorder settings are not used on replay");
  }

  // 1. Build every new part; the first that fails rejects the reload before anything is touched.
  std::string error;
  const auto reject = [&](std::string_view what) {
    spdlog::error("reload failed: {}; the running configuration stays", what);
    return "running; reload failed: " + heartbeat_reason(what);
  };
  std::optional<DetectionStages> stages;
  if (new_stages) {
    const bool camera_frames = c.replay ? c.replay_frames : next.camera.backend != config::CameraBackend::none;
    stages = make_detection_stages(next, camera_frames, error);
    if (!stages) return reject(error);
  }
  std::unique_ptr<output::UdpSender> sender;
  if (new_output) {
    auto opened = output::UdpSender::open(output::sender_options(next.alarm));
    if (!opened) return reject("alarm.destinations: " + opened.error().message);
    sender = std::move(opened).value();
  }
  std::unique_ptr<OdometryInput> odometry;
  if (new_odometry && next.tracking.enabled && !next.tracking.odometry.empty()) {
    auto opened = OdometryInput::open(next.tracking.odometry);
    if (!opened) return reject(opened.error().message);
    odometry = std::move(opened).value();
  }
  std::optional<RecordingParts> recording;
  if (new_recording) {
    recording = open_recording(next, error);
    if (!recording) return reject(error);
  }
  std::unique_ptr<camera::Camera> camera;
  if (new_camera && next.camera.backend != config::CameraBackend::none) {
    auto made = c.make_camera(next, options_);
    if (!made.ok()) return reject("camera: " + made.error);
    camera = std::move(made.camera);
  }

  // 2. Swap in what needs no pause: the log level, the output, and the detection settings and
  // stages, which the pipeline thread takes between two cycles.
  if (changed(changes, "node.log_level")) {
    if (!options_.log_level.empty()) {
      spdlog::info("reload: node.log_level stays {}, as --log-level says", options_.log_level);
    } else {
      configure_logging(next.node.log_level);
    }
  }
  if (sender) {
    std::unique_ptr<output::UdpSender> replaced;
    {
      std::lock_guard lock(c.publisher_mutex);
      replaced = c.publisher->replace_sender(next.node.name, std::move(sender));
    }
  }
  pipeline::StageUpdate update;
  update.decision = decision_settings(next);
  const bool restart_tracking = changed_in(changes, "tracking");
  OdometryInput* new_odometry_input = odometry.get();
  if (new_odometry) {
    if (c.odometry) c.replaced_odometry.push_back(std::move(c.odometry));
    c.odometry = std::move(odometry);
  }
  if (stages) {
    update.laser = std::move(stages->laser);
    update.replace_camera = true;
    update.camera = std::move(stages->camera);
    c.set_frame_gate(stages->frame_gate);
  }
  update.also = [sink = c.sink.get(), next, restart_tracking, new_odometry, new_odometry_input,
                 raw = &c, model = stages ? std::optional<std::pair<std::string, std::string>>(
                                                {stages->model_path, stages->model_crc32})
                                          : std::nullopt] {
    sink->apply(next, restart_tracking);
    if (new_odometry) sink->set_odometry(new_odometry_input);
    // With the stages it describes, so that no heartbeat names a model the cycles do not use.
    if (model) raw->set_laser_model(model->first, model->second);
  };
  c.pipeline->update_between_cycles(std::move(update));
  if (stages) spdlog::info("laser model: {} (crc32 {})", stages->model_path, stages->model_crc32);

  // 3. The sensors and the recorder whose settings changed: the old stop, then the new start.
  if (new_laser || new_camera) {
    if (new_laser && c.laser) c.laser->stop();
    if (new_camera) {
      if (c.camera) c.camera->stop();
      c.camera.reset();
    }
    if (new_recording) {
      if (c.recording.laser) c.recording.laser->stop();
      if (c.recording.camera) c.recording.camera->stop();
      if (c.recording.writer) {
        if (const auto st = c.recording.writer->close(); !st.ok()) spdlog::error("recording: {}", st.error().message);
      }
      c.recording = std::move(*recording);
    }
    if (new_laser) {
      c.laser.reset();
      c.make_laser_driver(next);
      c.laser->start();
    }
    if (new_camera) {
      c.camera = std::move(camera);
      if (c.camera) {
        c.set_camera_driver_state(SensorState::down, "opening the camera");
        c.camera->start();
      } else {
        c.set_camera_driver_state(SensorState::off, "no camera configured");
      }
    }
  }

  config_ = next;
  c.config = std::move(next);
  spdlog::info("reload: {} setting(s) applied", changes.changes.size());
  return "running; configuration reloaded";
}

}  // namespace ugvwatch::daemon
