#include "ugvwatch/config/changes.hpp"

#include <algorithm>

#include "schema.hpp"

namespace ugvwatch::config {

std::string_view to_string(ReloadScope scope) {
  switch (scope) {
    case ReloadScope::live:
      return "live";
    case ReloadScope::detectors:
      return "detectors";
    case ReloadScope::laser_driver:
      return "laser_driver";
    case ReloadScope::camera_driver:
      return "camera_driver";
    case ReloadScope::output:
      return "output";
    case ReloadScope::recorder:
      return "recorder";
    case ReloadScope::mqtt_client:
      return "mqtt_client";
    case ReloadScope::process:
      return "process";
  }
  return "?";
}

bool ConfigChanges::affects(ReloadScope scope) const {
  return std::any_of(changes.begin(), changes.end(),
                     [scope](const SettingChange& c) { return c.scope == scope; });
}

ConfigChanges compare_configs(const Config& running, const Config& reloaded) {
  ConfigChanges result;
  // Comparing the TOML text is exact: every double prints as its shortest round-trip form.
  for (const auto& setting : detail::settings()) {
    auto before = setting.effective(running);
    auto after = setting.effective(reloaded);
    if (before != after)
      result.changes.push_back({setting.key(), std::move(before), std::move(after), setting.scope});
  }
  return result;
}

}  // namespace ugvwatch::config
