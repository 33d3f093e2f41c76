// The fleet output over MQTT (docs/mqtt.md): the alarm documents published to a broker on the
// node's topics, with a retained "online" on its status topic at every connect and "offline" as
// its last will and on a clean stop.
//
// Nothing here makes the pipeline wait for the network. offer() copies the document into the
// bounded OutgoingQueue and returns. Two threads of this class do the rest:
// - the network thread connects without blocking (mosquitto_connect_async; only a DNS name is
//   resolved there), runs libmosquitto's loop, and on a failure waits and connects again with a
//   back-off that doubles from backoff_min to backoff_max (reset by a successful connect);
// - the sender thread takes documents from the queue and hands them to libmosquitto only while
//   connected and while fewer than `max_in_flight` are unacknowledged, so that libmosquitto's own
//   queue, which has no bound, never holds more than that.
// Each change of the connection's state is logged once (not per message or per attempt), and is
// what status() reports for the heartbeat. No exception leaves either thread.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "ugvwatch/mqtt/broker_options.hpp"
#include "ugvwatch/mqtt/outgoing_queue.hpp"
#include "ugvwatch/output/fleet_output.hpp"
#include "ugvwatch/output/result.hpp"

struct mosquitto;

namespace ugvwatch::mqtt {

struct MqttOutputOptions {
  BrokerOptions broker;
  std::string node;  // the client id and the middle of the topics
  int qos_detection = 1;
  int qos_heartbeat = 0;
  std::size_t queue_detections = 256;
  std::size_t queue_heartbeats = 4;
  std::size_t max_in_flight = 20;
  std::chrono::milliseconds backoff_min{500};
  std::chrono::milliseconds backoff_max{10000};
  // How long a stop waits for the broker to acknowledge "offline" (SIGTERM allows 2 s in all).
  std::chrono::milliseconds stop_timeout{500};
};

struct MqttStatus {
  bool connected = false;
  std::string reason;  // why not connected ("" while connected)
  std::uint64_t dropped_detections = 0;
  std::uint64_t dropped_heartbeats = 0;
  std::uint64_t published = 0;  // documents handed to the broker's connection
};

class MqttOutput final : public output::FleetOutput {
 public:
  // Makes the client (no connection yet); an error names the setting at fault.
  static output::Result<std::unique_ptr<MqttOutput>> create(MqttOutputOptions options);
  ~MqttOutput() override;
  MqttOutput(const MqttOutput&) = delete;
  MqttOutput& operator=(const MqttOutput&) = delete;

  void start();
  // Publishes "offline" when connected, disconnects and joins the threads; idempotent.
  void stop();

  void offer(output::DocumentKind kind, std::string_view document) override;

  [[nodiscard]] MqttStatus status() const;
  [[nodiscard]] const MqttOutputOptions& options() const { return options_; }

 private:
  struct Callbacks;
  explicit MqttOutput(MqttOutputOptions options);

  void network_loop();
  void send_loop();
  void shut_down_connection();
  // Sets the state and logs it when it changed.
  void set_state(bool connected, std::string reason);
  void wait_backoff(std::chrono::milliseconds delay);

  MqttOutputOptions options_;
  NodeTopics topics_;
  OutgoingQueue queue_;
  std::unique_ptr<mosquitto, void (*)(mosquitto*)> client_;

  mutable std::mutex state_mutex_;
  std::condition_variable state_changed_;
  bool connected_ = false;     // guarded by state_mutex_
  std::string reason_;         // guarded by state_mutex_
  bool stopping_ = false;      // guarded by state_mutex_
  std::string refusal_;        // the last CONNACK refusal, network thread only
  bool connack_received_ = false;  // accepted in this round of the loop; network thread only
  std::atomic<int> in_flight_{0};
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> failed_detections_{0};
  int status_mid_ = -1;               // the last "online"/"offline"; network thread only
  bool status_acknowledged_ = false;  // network thread only
  bool started_ = false;
  std::thread network_thread_;
  std::thread send_thread_;
};

}  // namespace ugvwatch::mqtt
