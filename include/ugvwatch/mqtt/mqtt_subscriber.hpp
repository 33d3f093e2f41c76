// A subscriber to the topics of one node or of all (`+`), for `ugvwatch listen --mqtt` and for
// tests: connects, subscribes at QoS 1 on every connect (the session is clean, so a reconnect
// must subscribe again), and hands each message to a callback. The caller's thread drives it
// with poll(); a lost broker is reconnected with a back-off, reported once per change.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "ugvwatch/mqtt/broker_options.hpp"
#include "ugvwatch/output/result.hpp"

struct mosquitto;

namespace ugvwatch::mqtt {

struct ReceivedMessage {
  std::string_view topic;
  std::string_view payload;
  bool retained = false;
};

class MqttSubscriber {
 public:
  using OnMessage = std::function<void(const ReceivedMessage&)>;
  using OnState = std::function<void(bool connected, const std::string& reason)>;

  // `node`: a node name or "+" for all. `client_id` "" = one made up from the process id.
  static output::Result<std::unique_ptr<MqttSubscriber>> create(BrokerOptions broker, std::string node,
                                                                 OnMessage on_message, OnState on_state = {},
                                                                 std::string client_id = "");
  ~MqttSubscriber();
  MqttSubscriber(const MqttSubscriber&) = delete;
  MqttSubscriber& operator=(const MqttSubscriber&) = delete;

  // Runs the connection for up to `duration`, calling the callbacks on this thread.
  void poll(std::chrono::milliseconds duration);
  // True once the broker acknowledged the subscriptions of the current connection.
  [[nodiscard]] bool subscribed() const { return subscribed_; }

 private:
  struct Callbacks;
  MqttSubscriber(BrokerOptions broker, std::string node, OnMessage on_message, OnState on_state);
  void report(bool connected, std::string reason);

  BrokerOptions broker_;
  std::string filter_;
  OnMessage on_message_;
  OnState on_state_;
  std::unique_ptr<mosquitto, void (*)(mosquitto*)> client_;
  bool socket_open_ = false;
  bool connected_ = false;
  bool subscribed_ = false;
  int subscribe_mid_ = -1;
  std::string refusal_;
  bool reported_connected_ = false;
  std::string last_reason_ = "-";  // nothing reported yet
  std::chrono::milliseconds backoff_{200};
  std::chrono::steady_clock::time_point next_attempt_{};
};

}  // namespace ugvwatch::mqtt
