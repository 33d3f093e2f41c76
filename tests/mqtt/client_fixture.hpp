// Test support for MqttOutput on its own: the client's options against a loopback broker, with
// quick back-off, and the detection documents it is offered.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "ugvwatch/mqtt/mqtt_output.hpp"

namespace ugvwatch::testing {

inline mqtt::MqttOutputOptions mqtt_client_options(std::uint16_t port, const std::string& node) {
  mqtt::MqttOutputOptions o;
  o.broker.host = "127.0.0.1";
  o.broker.port = port;
  o.broker.keepalive_s = 5;
  o.node = node;
  o.queue_detections = 256;
  o.backoff_min = std::chrono::milliseconds(20);
  o.backoff_max = std::chrono::milliseconds(200);
  return o;
}

// A detection document of `node` numbered `seq`, as the daemon's encoder writes one.
inline std::string detection_document(const std::string& node, std::uint64_t seq) {
  return R"({"v":1,"type":"detection","node":")" + node + R"(","seq":)" + std::to_string(seq) +
         R"(,"stamp_ns":1,"sent_ns":2,"fusion":"mean","alarm":false,"humans":[]})";
}

}  // namespace ugvwatch::testing
