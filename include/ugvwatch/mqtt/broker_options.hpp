// How to reach an MQTT broker: address, credentials and TLS, as the daemon's [mqtt] section and
// `ugvwatch listen --mqtt` give them (docs/mqtt.md). Plain values: the configuration is mapped
// onto them in src/wiring, and the password is read from its file before it gets here.
#pragma once

#include <cstdint>
#include <string>

namespace ugvwatch::mqtt {

struct BrokerOptions {
  std::string host;
  std::uint16_t port = 1883;
  bool tls = false;
  std::string username;   // "" = none sent
  std::string password;   // the password itself (read from mqtt.password_file)
  std::string ca_file;    // TLS: "" = the system's certificate authorities
  std::string cert_file;  // TLS client certificate and its key, both or neither
  std::string key_file;
  int keepalive_s = 30;

  // "mqtt://HOST:PORT" or "mqtts://HOST:PORT", for logs and messages.
  [[nodiscard]] std::string url() const;
};

// The topics of one node (docs/mqtt.md): ugvwatch/<node>/detection, .../heartbeat, .../status.
struct NodeTopics {
  std::string detection;
  std::string heartbeat;
  std::string status;
  static NodeTopics of(const std::string& node);
};

}  // namespace ugvwatch::mqtt
