#include "ugvwatch/mqtt/mqtt_output.hpp"

#include <mosquitto.h>

#include <algorithm>
#include <cerrno>

#include "mosquitto_client.hpp"
#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/output/alarm_types.hpp"

namespace ugvwatch::mqtt {

namespace {
constexpr int kLoopTimeoutMs = 100;

// The body of one of our threads: an exception is logged, never let out (docs/reliability.md).
template <typename Body>
void guarded(std::string_view name, Body&& body) noexcept {
  try {
    body();
  } catch (const std::exception& e) {
    try {
      spdlog::error("mqtt: {} thread failed: {}", name, e.what());
    } catch (...) {
    }
  } catch (...) {
    try {
      spdlog::error("mqtt: {} thread failed", name);
    } catch (...) {
    }
  }
}
}  // namespace

// libmosquitto's callbacks, all called on the network thread from inside mosquitto_loop().
struct MqttOutput::Callbacks {
  static MqttOutput& self(void* owner) { return *static_cast<MqttOutput*>(owner); }

  static void on_connect(mosquitto* client, void* owner, int rc) noexcept {
    guarded("network", [&] {
      auto& o = self(owner);
      if (rc != 0) {
        o.refusal_ = detail::describe_refusal(rc);
        return;
      }
      o.refusal_.clear();
      // What was in flight on the last connection is resent by libmosquitto or gone with it; the
      // count starts over, so a lost acknowledgement cannot hold the sender back for good.
      o.in_flight_ = 0;
      // Retained, on every connect: a broker restarted without persistence has forgotten it.
      static constexpr std::string_view online = "online";
      int mid = 0;
      mosquitto_publish(client, &mid, o.topics_.status.c_str(), static_cast<int>(online.size()), online.data(), 1,
                        true);
      o.status_mid_ = mid;
      // Connected for the sender only once mosquitto_loop() returns: libmosquitto resends what
      // was unacknowledged on the last connection after this callback, and new documents must
      // queue behind those, not overtake them.
      o.connack_received_ = true;
    });
  }

  static void on_disconnect(mosquitto*, void* owner, int) noexcept {
    guarded("network", [&] {
      auto& o = self(owner);
      {
        std::lock_guard lock(o.state_mutex_);
        if (o.connected_) o.reason_ = "connection to " + o.options_.broker.url() + " lost";
        o.connected_ = false;
      }
      o.state_changed_.notify_all();
    });
  }

  static void on_publish(mosquitto*, void* owner, int mid) noexcept {
    auto& o = self(owner);
    if (mid == o.status_mid_) {
      o.status_acknowledged_ = true;
      return;
    }
    --o.in_flight_;
    { std::lock_guard lock(o.state_mutex_); }  // the sender's wait sees the new count
    o.state_changed_.notify_all();
  }
};

output::Result<std::unique_ptr<MqttOutput>> MqttOutput::create(MqttOutputOptions options) {
  std::unique_ptr<MqttOutput> output(new MqttOutput(std::move(options)));
  auto client = detail::make_client(output->options_.broker, output->options_.node, output.get());
  if (!client) return client.error();
  auto* raw = client.value().release();
  output->client_.reset(raw);
  mosquitto_connect_callback_set(raw, &Callbacks::on_connect);
  mosquitto_disconnect_callback_set(raw, &Callbacks::on_disconnect);
  mosquitto_publish_callback_set(raw, &Callbacks::on_publish);
  mosquitto_max_inflight_messages_set(raw, static_cast<unsigned>(output->options_.max_in_flight));
  // The last will: what the broker publishes when the connection dies without a DISCONNECT.
  static constexpr std::string_view offline = "offline";
  const int rc = mosquitto_will_set(raw, output->topics_.status.c_str(), static_cast<int>(offline.size()),
                                    offline.data(), 1, true);
  if (rc != MOSQ_ERR_SUCCESS)
    return output::Error{"mqtt: the last will cannot be set: " + detail::describe_failure(rc, errno)};
  return output;
}

MqttOutput::MqttOutput(MqttOutputOptions options)
    : options_(std::move(options)),
      topics_(NodeTopics::of(options_.node)),
      queue_(options_.queue_detections, options_.queue_heartbeats),
      client_(nullptr, [](mosquitto* client) { mosquitto_destroy(client); }),
      reason_("connecting to " + options_.broker.url()) {}

MqttOutput::~MqttOutput() { stop(); }

void MqttOutput::start() {
  if (started_) return;
  started_ = true;
  spdlog::info("mqtt: publishing to {} as {} (detections QoS {}, heartbeats QoS {})", options_.broker.url(),
               options_.node, options_.qos_detection, options_.qos_heartbeat);
  network_thread_ = std::thread([this] { guarded("network", [this] { network_loop(); }); });
  send_thread_ = std::thread([this] { guarded("sender", [this] { send_loop(); }); });
}

void MqttOutput::stop() {
  if (!started_) return;
  {
    std::unique_lock lock(state_mutex_);
    if (stopping_) return;
    // What the pipeline handed over last goes out before "offline", while the broker is there.
    state_changed_.wait_for(lock, options_.stop_timeout, [this] { return !connected_ || queue_.size() == 0; });
    stopping_ = true;
  }
  state_changed_.notify_all();
  queue_.close();
  if (send_thread_.joinable()) send_thread_.join();
  if (network_thread_.joinable()) network_thread_.join();
}

void MqttOutput::offer(output::DocumentKind kind, std::string_view document) { queue_.push(kind, document); }

MqttStatus MqttOutput::status() const {
  MqttStatus s;
  {
    std::lock_guard lock(state_mutex_);
    s.connected = connected_;
    s.reason = reason_;
  }
  const auto counters = queue_.counters();
  s.dropped_detections = counters.dropped_detections + failed_detections_.load();
  s.dropped_heartbeats = counters.dropped_heartbeats;
  s.published = published_.load();
  return s;
}

void MqttOutput::set_state(bool connected, std::string reason) {
  {
    std::lock_guard lock(state_mutex_);
    if (connected == connected_ && reason == reason_) return;
    connected_ = connected;
    reason_ = reason;
  }
  state_changed_.notify_all();
  const auto backoff_s = static_cast<double>(options_.backoff_max.count()) / 1000.0;
  if (connected) {
    spdlog::info("mqtt: connected to {} as {}", options_.broker.url(), options_.node);
  } else if (reason.starts_with(detail::refused_prefix)) {
    spdlog::error("mqtt: {}; retrying, backing off up to {} s", reason, backoff_s);
  } else {
    spdlog::warn("mqtt: {}; retrying, backing off up to {} s", reason, backoff_s);
  }
}

void MqttOutput::wait_backoff(std::chrono::milliseconds delay) {
  std::unique_lock lock(state_mutex_);
  state_changed_.wait_for(lock, delay, [this] { return stopping_; });
}

void MqttOutput::network_loop() {
  auto* client = client_.get();
  const auto& broker = options_.broker;
  auto backoff = options_.backoff_min;
  bool socket_open = false;
  const auto failed = [&](std::string why) {
    socket_open = false;
    set_state(false, std::move(why));
    wait_backoff(backoff);
    backoff = std::min(backoff * 2, options_.backoff_max);
  };
  while (true) {
    bool connected = false;
    {
      std::lock_guard lock(state_mutex_);
      if (stopping_) break;
      connected = connected_;
    }
    if (!socket_open) {
      errno = 0;
      // Non-blocking: only a host name's lookup waits here, on this thread of ours.
      const int rc = mosquitto_connect_async(client, broker.host.c_str(), broker.port, broker.keepalive_s);
      if (rc != MOSQ_ERR_SUCCESS) {
        failed("cannot connect to " + broker.url() + ": " + detail::describe_failure(rc, errno));
        continue;
      }
      socket_open = true;
    }
    errno = 0;
    const int rc = mosquitto_loop(client, kLoopTimeoutMs, 1);
    if (rc == MOSQ_ERR_SUCCESS) {
      if (connack_received_) {
        connack_received_ = false;
        set_state(true, "");
      }
      if (connected) backoff = options_.backoff_min;
      continue;
    }
    connack_received_ = false;
    const int saved_errno = errno;
    std::string why;
    if (!refusal_.empty()) {
      why = refusal_;
      refusal_.clear();
    } else {
      why = (connected ? "connection to " + broker.url() + " lost: " : "cannot connect to " + broker.url() + ": ") +
            detail::describe_failure(rc, saved_errno);
    }
    failed(std::move(why));
  }
  if (socket_open) shut_down_connection();
}

void MqttOutput::shut_down_connection() {
  auto* client = client_.get();
  bool connected = false;
  {
    std::lock_guard lock(state_mutex_);
    connected = connected_;
  }
  if (!connected) return;
  // A DISCONNECT makes the broker discard the last will: "offline" is published by us first.
  static constexpr std::string_view offline = "offline";
  status_acknowledged_ = false;
  int mid = 0;
  if (mosquitto_publish(client, &mid, topics_.status.c_str(), static_cast<int>(offline.size()), offline.data(), 1,
                        true) == MOSQ_ERR_SUCCESS) {
    status_mid_ = mid;
    const auto deadline = std::chrono::steady_clock::now() + options_.stop_timeout;
    while (!status_acknowledged_ && std::chrono::steady_clock::now() < deadline) {
      if (mosquitto_loop(client, 20, 1) != MOSQ_ERR_SUCCESS) break;
    }
  }
  mosquitto_disconnect(client);
  for (int i = 0; i < 5; ++i) {
    if (mosquitto_loop(client, 20, 1) != MOSQ_ERR_SUCCESS) break;
  }
  {
    std::lock_guard lock(state_mutex_);
    connected_ = false;
    reason_ = "stopped";
  }
  spdlog::info("mqtt: disconnected from {} ({}offline published)", options_.broker.url(),
               status_acknowledged_ ? "" : "not acknowledged: ");
}

void MqttOutput::send_loop() {
  auto* client = client_.get();
  QueuedDocument document;
  document.payload.reserve(output::max_datagram_bytes);
  const auto room = [this] { return connected_ && in_flight_.load() < static_cast<int>(options_.max_in_flight); };
  while (true) {
    {
      std::unique_lock lock(state_mutex_);
      state_changed_.wait_for(lock, std::chrono::milliseconds(200), [&] { return stopping_ || room(); });
      if (stopping_) return;
      if (!room()) continue;
    }
    if (!queue_.pop(document, std::chrono::milliseconds(200))) continue;
    const bool detection = document.kind == output::DocumentKind::detection;
    const auto& topic = detection ? topics_.detection : topics_.heartbeat;
    const int qos = detection ? options_.qos_detection : options_.qos_heartbeat;
    ++in_flight_;
    const int rc = mosquitto_publish(client, nullptr, topic.c_str(), static_cast<int>(document.payload.size()),
                                     document.payload.data(), qos, false);
    if (rc == MOSQ_ERR_SUCCESS) {
      ++published_;
      { std::lock_guard lock(state_mutex_); }  // a stop waiting for the queue to drain sees it
      state_changed_.notify_all();
    } else {
      // The connection went between the check and the call: this one is lost, and counted.
      --in_flight_;
      if (detection) ++failed_detections_;
    }
  }
}

}  // namespace ugvwatch::mqtt
