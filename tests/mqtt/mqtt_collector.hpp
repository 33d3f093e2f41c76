// Test support: a subscriber to a node's topics on a thread of its own, keeping every message,
// with waits on what has arrived (no sleeps).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ugvwatch/mqtt/mqtt_subscriber.hpp"
#include "ugvwatch/output/datagram_parser.hpp"

namespace ugvwatch::testing {

struct CollectedMessage {
  std::string topic;
  std::string payload;
  bool retained = false;
  std::optional<output::AlarmMessage> parsed;  // detection and heartbeat topics
  std::string invalid;                         // why a document did not parse ("" = it did)
};

class MqttCollector {
 public:
  explicit MqttCollector(std::uint16_t port, std::string node = "+") {
    mqtt::BrokerOptions broker;
    broker.host = "127.0.0.1";
    broker.port = port;
    broker.keepalive_s = 5;
    auto made = mqtt::MqttSubscriber::create(
        broker, std::move(node), [this](const mqtt::ReceivedMessage& m) { keep(m); }, {},
        "test-collector-" + std::to_string(port) + "-" + std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    if (!made) throw std::runtime_error(made.error().message);
    subscriber_ = std::move(made).value();
    thread_ = std::thread([this] {
      while (!stop_) {
        subscriber_->poll(std::chrono::milliseconds(50));
        const bool subscribed = subscriber_->subscribed();
        std::lock_guard lock(mutex_);
        if (subscribed != subscribed_) {
          subscribed_ = subscribed;
          changed_.notify_all();
        }
      }
    });
  }
  ~MqttCollector() {
    stop_ = true;
    thread_.join();
  }

  // Waits until `pred(messages)` holds (under the lock) or `timeout`; its last value.
  template <typename Pred>
  bool wait_for(Pred pred, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return pred(messages_); });
  }
  bool wait_subscribed(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return subscribed_; });
  }
  std::vector<CollectedMessage> messages() {
    std::lock_guard lock(mutex_);
    return messages_;
  }

 private:
  void keep(const mqtt::ReceivedMessage& m) {
    CollectedMessage c{std::string(m.topic), std::string(m.payload), m.retained, std::nullopt, ""};
    if (!c.topic.ends_with("/status")) {
      // Not thrown: this runs inside libmosquitto's C code.
      auto parsed = output::parse_datagram(c.payload);
      if (parsed) {
        c.parsed = std::move(parsed).value();
      } else {
        c.invalid = parsed.error().to_string();
      }
    }
    std::lock_guard lock(mutex_);
    messages_.push_back(std::move(c));
    changed_.notify_all();
  }

  std::unique_ptr<mqtt::MqttSubscriber> subscriber_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<CollectedMessage> messages_;
  bool subscribed_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// The `seq` of every document on topics ending in `suffix` ("/detection", "/heartbeat").
inline std::vector<std::uint64_t> seqs_on(const std::vector<CollectedMessage>& messages, std::string_view suffix) {
  std::vector<std::uint64_t> seqs;
  for (const auto& m : messages) {
    if (!m.topic.ends_with(suffix) || !m.parsed) continue;
    std::visit([&](const auto& doc) { seqs.push_back(doc.seq); }, *m.parsed);
  }
  return seqs;
}

inline std::vector<std::string> statuses(const std::vector<CollectedMessage>& messages) {
  std::vector<std::string> out;
  for (const auto& m : messages)
    if (m.topic.ends_with("/status")) out.push_back(m.payload);
  return out;
}

}  // namespace ugvwatch::testing
