// MqttOutput on its own against a real broker (Debian's mosquitto on a loopback port of the
// test's own): the client's threads, its queue and its reconnection, without the daemon around
// it, so that a sanitizer tree checks them in a binary that builds quickly.
#include <catch2/catch.hpp>

#include <set>

#include "mqtt_collector.hpp"
#include "support/mosquitto_broker.hpp"
#include "ugvwatch/mqtt/mqtt_output.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

mqtt::MqttOutputOptions client_options(std::uint16_t port) {
  mqtt::MqttOutputOptions o;
  o.broker.host = "127.0.0.1";
  o.broker.port = port;
  o.broker.keepalive_s = 5;
  o.node = "unit1";
  o.queue_detections = 256;
  o.backoff_min = 20ms;
  o.backoff_max = 200ms;
  return o;
}

std::string detection(std::uint64_t seq) {
  return R"({"v":1,"type":"detection","node":"unit1","seq":)" + std::to_string(seq) +
         R"(,"stamp_ns":1,"sent_ns":2,"fusion":"mean","alarm":false,"humans":[]})";
}

template <typename Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);  // polls the client's own status; there is no event to wait on
  }
  return true;
}

}  // namespace

TEST_CASE("mqtt client: documents reach the broker at QoS 1, and a dead broker costs offer() nothing",
          "[mqtt][broker][client]") {
  testing::MosquittoBroker broker;
  testing::MqttCollector subscriber(broker.port(), "unit1");
  REQUIRE(subscriber.wait_subscribed(10s));
  auto client = mqtt::MqttOutput::create(client_options(broker.port())).value();
  client->start();
  REQUIRE(wait_until([&] { return client->status().connected; }, 10s));
  // Within the queue's room: however slowly the broker acknowledges, none is dropped.
  for (std::uint64_t i = 0; i < 200; ++i) client->offer(output::DocumentKind::detection, detection(i));
  REQUIRE(subscriber.wait_for([](const auto& m) { return testing::seqs_on(m, "/detection").size() >= 200; }, 20s));
  const auto seqs = testing::seqs_on(subscriber.messages(), "/detection");
  const std::set<std::uint64_t> distinct(seqs.begin(), seqs.end());
  CHECK(distinct.size() == 200);
  CHECK(client->status().connected);
  CHECK(client->status().dropped_detections == 0);

  broker.kill();
  REQUIRE(wait_until([&] { return !client->status().connected; }, 10s));
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t i = 200; i < 1200; ++i) client->offer(output::DocumentKind::detection, detection(i));
  CHECK(std::chrono::steady_clock::now() - t0 < 1s);
  const auto down = client->status();
  CHECK(down.reason.find(broker.url()) != std::string::npos);
  // 1000 offered into a room of 256 while nothing can leave: the oldest 744 are dropped.
  CHECK(down.dropped_detections >= 744);

  broker.start();
  testing::MqttCollector after(broker.port(), "unit1");
  REQUIRE(after.wait_subscribed(10s));
  REQUIRE(wait_until([&] { return client->status().connected; }, 10s));
  for (std::uint64_t i = 1200; i < 1210; ++i) client->offer(output::DocumentKind::detection, detection(i));
  REQUIRE(after.wait_for(
      [](const auto& m) {
        const auto s = testing::seqs_on(m, "/detection");
        return !s.empty() && s.back() == 1209;
      },
      10s));
  client->stop();
  CHECK(after.wait_for(
      [](const auto& m) {
        const auto s = testing::statuses(m);
        return !s.empty() && s.back() == "offline";
      },
      5s));
}
