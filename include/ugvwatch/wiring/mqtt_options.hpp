// From the [mqtt] settings to the MQTT client's options (docs/mqtt.md): the broker URL parsed,
// the password read from its file, the node name as client id and topic. An error names the key.
#pragma once

#include <string>

#include "ugvwatch/config/config.hpp"
#include "ugvwatch/mqtt/mqtt_output.hpp"
#include "ugvwatch/output/result.hpp"

namespace ugvwatch::wiring {

// The password file's first line, without its line break. A relative name is looked up in
// $CREDENTIALS_DIRECTORY when that is set (systemd's LoadCredential=), else as given.
[[nodiscard]] output::Result<std::string> read_password_file(const std::string& path, std::string_view key);

// For a configuration with mqtt.url set.
[[nodiscard]] output::Result<mqtt::MqttOutputOptions> mqtt_output_options(const config::Config& config);

}  // namespace ugvwatch::wiring
