#include "ugvwatch/wiring/mqtt_options.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace ugvwatch::wiring {

output::Result<std::string> read_password_file(const std::string& path, std::string_view key) {
  std::filesystem::path file(path);
  if (file.is_relative()) {
    if (const char* credentials = std::getenv("CREDENTIALS_DIRECTORY"); credentials != nullptr && *credentials)
      file = std::filesystem::path(credentials) / file;
  }
  std::ifstream in(file);
  if (!in) return output::Error{std::string(key) + ": cannot read " + file.string() + ": " + std::strerror(errno)};
  std::string password;
  std::getline(in, password);
  if (!password.empty() && password.back() == '\r') password.pop_back();
  if (password.empty()) return output::Error{std::string(key) + ": " + file.string() + " holds no password"};
  return password;
}

output::Result<mqtt::MqttOutputOptions> mqtt_output_options(const config::Config& config) {
  const auto& m = config.mqtt;
  auto address = config::parse_broker_url(m.url);
  if (!address) return output::Error{"mqtt.url: " + address.errors().front().message};
  mqtt::MqttOutputOptions o;
  o.broker.host = address.value().endpoint.host;
  o.broker.port = address.value().endpoint.port;
  o.broker.tls = address.value().tls;
  o.broker.username = m.username;
  if (!m.password_file.empty()) {
    auto password = read_password_file(m.password_file, "mqtt.password_file");
    if (!password) return password.error();
    o.broker.password = std::move(password).value();
  }
  o.broker.ca_file = m.ca_file;
  o.broker.cert_file = m.cert_file;
  o.broker.key_file = m.key_file;
  o.broker.keepalive_s = m.keepalive_s;
  o.node = config.node.name;
  o.qos_detection = m.qos_detection;
  o.qos_heartbeat = m.qos_heartbeat;
  o.queue_detections = static_cast<std::size_t>(m.queue_messages);
  o.backoff_min = std::chrono::milliseconds(m.reconnect_backoff_min_ms);
  o.backoff_max = std::chrono::milliseconds(m.reconnect_backoff_max_ms);
  return o;
}

}  // namespace ugvwatch::wiring
