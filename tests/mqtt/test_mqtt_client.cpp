// MqttOutput on its own against a real broker (Debian's mosquitto on a loopback port of the
// test's own): the client's threads, its queue and its reconnection, without the daemon around
// it, so that a sanitizer tree checks them in a binary that builds quickly.
#include <catch2/catch.hpp>
#include <set>

#include "client_fixture.hpp"
#include "mqtt_collector.hpp"
#include "support/mosquitto_broker.hpp"
#include "support/wait_for.hpp"
#include "ugvwatch/mqtt/mqtt_output.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

TEST_CASE("mqtt client: documents reach the broker at QoS 1, and a dead broker costs offer() nothing",
          "[mqtt][broker][client]") {
  testing::MosquittoBroker broker;
  testing::MqttCollector subscriber(broker.port(), "unit1");
  REQUIRE(subscriber.wait_subscribed(10s));
  auto client = mqtt::MqttOutput::create(testing::mqtt_client_options(broker.port(), "unit1")).value();
  client->start();
  REQUIRE(testing::wait_for([&] { return client->status().connected; }, 10s));
  // Within the queue's room: however slowly the broker acknowledges, none is dropped.
  for (std::uint64_t i = 0; i < 200; ++i)
    client->offer(output::DocumentKind::detection, testing::detection_document("unit1", i));
  REQUIRE(subscriber.wait_for([](const auto& m) { return testing::seqs_on(m, "/detection").size() >= 200; }, 20s));
  const auto seqs = testing::seqs_on(subscriber.messages(), "/detection");
  const std::set<std::uint64_t> distinct(seqs.begin(), seqs.end());
  CHECK(distinct.size() == 200);
  CHECK(client->status().connected);
  CHECK(client->status().dropped_detections == 0);

  broker.kill();
  REQUIRE(testing::wait_for([&] { return !client->status().connected; }, 10s));
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t i = 200; i < 1200; ++i)
    client->offer(output::DocumentKind::detection, testing::detection_document("unit1", i));
  CHECK(std::chrono::steady_clock::now() - t0 < 1s);
  const auto down = client->status();
  CHECK(down.reason.find(broker.url()) != std::string::npos);
  // 1000 offered into a room of 256 while nothing can leave: the oldest 744 are dropped.
  CHECK(down.dropped_detections >= 744);

  broker.start();
  testing::MqttCollector after(broker.port(), "unit1");
  REQUIRE(after.wait_subscribed(10s));
  REQUIRE(testing::wait_for([&] { return client->status().connected; }, 10s));
  for (std::uint64_t i = 1200; i < 1210; ++i)
    client->offer(output::DocumentKind::detection, testing::detection_document("unit1", i));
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
