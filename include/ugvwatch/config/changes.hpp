// What a reload (SIGHUP) changes: the settings that differ between the running configuration and
// the new one, and which part of the daemon has to be restarted to apply each.
#pragma once

#include <string>
#include <vector>

#include "ugvwatch/config/config.hpp"

namespace ugvwatch::config {

enum class ReloadScope {
  live,           // takes effect at the next cycle (thresholds, fusion rule, zone, log level, ...)
  detectors,      // the laser/vision/fusion/tracking stages are rebuilt (model files reread)
  laser_driver,   // the laser connection is closed and reopened
  camera_driver,  // the camera is closed and reopened
  output,         // the alarm sockets are reopened
  recorder,       // the recording is closed and a new one started
  mqtt_client,    // the MQTT client disconnects and connects again with the new settings
  process,        // cannot change while running: ugvwatchd must be restarted
};

[[nodiscard]] std::string_view to_string(ReloadScope scope);

struct SettingChange {
  std::string key;        // dotted, e.g. "laser.address"
  std::string old_value;  // TOML text
  std::string new_value;
  ReloadScope scope = ReloadScope::live;
  friend bool operator==(const SettingChange&, const SettingChange&) = default;
};

struct ConfigChanges {
  std::vector<SettingChange> changes;  // in file order

  [[nodiscard]] bool empty() const { return changes.empty(); }
  [[nodiscard]] bool affects(ReloadScope scope) const;
};

// pipeline.sync_tolerance_ms is compared by its effective value (it follows camera.fps when unset).
[[nodiscard]] ConfigChanges compare_configs(const Config& running, const Config& reloaded);

}  // namespace ugvwatch::config
