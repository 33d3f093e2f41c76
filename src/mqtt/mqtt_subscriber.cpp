#include "ugvwatch/mqtt/mqtt_subscriber.hpp"

#include <mosquitto.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <thread>

#include "mosquitto_client.hpp"

namespace ugvwatch::mqtt {

namespace {
constexpr std::chrono::milliseconds kBackoffMin{200};
constexpr std::chrono::milliseconds kBackoffMax{5000};
}  // namespace

struct MqttSubscriber::Callbacks {
  static MqttSubscriber& self(void* owner) { return *static_cast<MqttSubscriber*>(owner); }

  static void on_connect(mosquitto* client, void* owner, int rc) {
    auto& s = self(owner);
    if (rc != 0) {
      s.refusal_ = detail::describe_refusal(rc);
      return;
    }
    s.connected_ = true;
    s.backoff_ = kBackoffMin;
    // Subscribed at QoS 1: the broker delivers each message at the lower of this and its own QoS.
    int mid = 0;
    mosquitto_subscribe(client, &mid, s.filter_.c_str(), 1);
    s.subscribe_mid_ = mid;
    s.report(true, "");
  }

  static void on_subscribe(mosquitto*, void* owner, int mid, int, const int*) {
    auto& s = self(owner);
    if (mid == s.subscribe_mid_) s.subscribed_ = true;
  }

  static void on_message(mosquitto*, void* owner, const mosquitto_message* message) {
    auto& s = self(owner);
    if (message == nullptr || message->topic == nullptr || !s.on_message_) return;
    const auto* bytes = static_cast<const char*>(message->payload);
    s.on_message_({message->topic, std::string_view(bytes, bytes ? static_cast<std::size_t>(message->payloadlen) : 0),
                   message->retain});
  }
};

output::Result<std::unique_ptr<MqttSubscriber>> MqttSubscriber::create(BrokerOptions broker, std::string node,
                                                                       OnMessage on_message, OnState on_state,
                                                                       std::string client_id) {
  std::unique_ptr<MqttSubscriber> s(
      new MqttSubscriber(std::move(broker), std::move(node), std::move(on_message), std::move(on_state)));
  if (client_id.empty()) client_id = "ugvwatch-listen-" + std::to_string(::getpid());
  auto client = detail::make_client(s->broker_, client_id, s.get());
  if (!client) return client.error();
  s->client_.reset(client.value().release());
  mosquitto_connect_callback_set(s->client_.get(), &Callbacks::on_connect);
  mosquitto_subscribe_callback_set(s->client_.get(), &Callbacks::on_subscribe);
  mosquitto_message_callback_set(s->client_.get(), &Callbacks::on_message);
  return s;
}

MqttSubscriber::MqttSubscriber(BrokerOptions broker, std::string node, OnMessage on_message, OnState on_state)
    : broker_(std::move(broker)),
      filter_("ugvwatch/" + node + "/#"),
      on_message_(std::move(on_message)),
      on_state_(std::move(on_state)),
      client_(nullptr, [](mosquitto* client) { mosquitto_destroy(client); }) {}

MqttSubscriber::~MqttSubscriber() {
  if (client_ && socket_open_) {
    mosquitto_disconnect(client_.get());
    for (int i = 0; i < 3 && mosquitto_loop(client_.get(), 20, 1) == MOSQ_ERR_SUCCESS; ++i) {
    }
  }
}

void MqttSubscriber::report(bool connected, std::string reason) {
  if (connected == reported_connected_ && reason == last_reason_) return;
  reported_connected_ = connected;
  last_reason_ = reason;
  if (on_state_) on_state_(connected, reason);
}

void MqttSubscriber::poll(std::chrono::milliseconds duration) {
  const auto until = std::chrono::steady_clock::now() + duration;
  auto* client = client_.get();
  while (std::chrono::steady_clock::now() < until) {
    if (!socket_open_) {
      const auto now = std::chrono::steady_clock::now();
      if (now < next_attempt_) {
        std::this_thread::sleep_for(std::min(std::chrono::duration_cast<std::chrono::milliseconds>(next_attempt_ - now),
                                             std::chrono::duration_cast<std::chrono::milliseconds>(until - now)));
        continue;
      }
      errno = 0;
      const int rc = mosquitto_connect_async(client, broker_.host.c_str(), broker_.port, broker_.keepalive_s);
      if (rc != MOSQ_ERR_SUCCESS) {
        connected_ = false;
        report(false, "cannot connect to " + broker_.url() + ": " + detail::describe_failure(rc, errno));
        next_attempt_ = std::chrono::steady_clock::now() + backoff_;
        backoff_ = std::min(backoff_ * 2, kBackoffMax);
        continue;
      }
      socket_open_ = true;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
    errno = 0;
    const int rc = mosquitto_loop(client, static_cast<int>(std::clamp<std::int64_t>(left.count(), 1, 100)), 1);
    if (rc == MOSQ_ERR_SUCCESS) continue;
    const int saved_errno = errno;
    std::string why = !refusal_.empty() ? refusal_
                                        : (connected_ ? "connection to " : "cannot connect to ") + broker_.url() +
                                              (connected_ ? " lost: " : ": ") + detail::describe_failure(rc, saved_errno);
    refusal_.clear();
    socket_open_ = false;
    subscribed_ = false;
    connected_ = false;
    report(false, why);
    next_attempt_ = std::chrono::steady_clock::now() + backoff_;
    backoff_ = std::min(backoff_ * 2, kBackoffMax);
  }
}

}  // namespace ugvwatch::mqtt
