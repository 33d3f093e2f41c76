// mqtts://: the fleet output over TLS to a real broker (Debian's mosquitto with a TLS listener and
// certificates of the test's own CA): the broker's certificate checked against mqtt.ca_file, a
// client certificate where the broker asks for one, and a broker that cannot be trusted refused
// with a reason, while the client keeps trying and offer() still costs nothing.
//
// Cost: the certificates (openssl, under a second), three broker runs and TLS handshakes: 2-4 s.
#include <catch2/catch.hpp>

#include "client_fixture.hpp"
#include "mqtt_collector.hpp"
#include "support/mosquitto_broker.hpp"
#include "support/test_certificates.hpp"
#include "support/wait_for.hpp"
#include "ugvwatch/mqtt/mqtt_output.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

mqtt::MqttOutputOptions tls_client(std::uint16_t port, const std::string& ca_file) {
  auto o = testing::mqtt_client_options(port, "tls1");
  o.broker.tls = true;
  o.broker.ca_file = ca_file;
  return o;
}

// Offers 20 detections and waits for all of them at the plain listener's subscriber.
void deliver_through(mqtt::MqttOutput& client, testing::MqttCollector& subscriber) {
  REQUIRE(testing::wait_for([&] { return client.status().connected; }, 10s));
  for (std::uint64_t i = 0; i < 20; ++i)
    client.offer(output::DocumentKind::detection, testing::detection_document("tls1", i));
  CHECK(
      subscriber.wait_for([](const auto& m) { return testing::seqs_on(m, "/detection").size() >= 20; }, 10s));
}

}  // namespace

TEST_CASE("mqtts: the broker's certificate is checked against ca_file, and the documents arrive",
          "[mqtt][broker][tls]") {
  testing::TestCertificates certificates;
  testing::MosquittoBroker broker(
      std::nullopt,
      testing::BrokerTls{certificates.ca_file(), certificates.server_cert(), certificates.server_key()});
  testing::MqttCollector subscriber(broker.port(), "tls1");
  REQUIRE(subscriber.wait_subscribed(10s));
  auto client = mqtt::MqttOutput::create(tls_client(broker.tls_port(), certificates.ca_file())).value();
  client->start();
  deliver_through(*client, subscriber);
  client->stop();
  CHECK(subscriber.wait_for(
      [](const auto& m) {
        const auto s = testing::statuses(m);
        return !s.empty() && s.back() == "offline";
      },
      5s));
}

TEST_CASE(
    "mqtts: a broker whose certificate another CA signed is not trusted, and the reason is in the status",
    "[mqtt][broker][tls]") {
  testing::TestCertificates certificates;
  testing::TestCertificates strangers;  // another CA: the broker's certificate is not from it
  testing::MosquittoBroker broker(
      std::nullopt,
      testing::BrokerTls{certificates.ca_file(), certificates.server_cert(), certificates.server_key()});
  testing::MqttCollector subscriber(broker.port(), "tls1");
  REQUIRE(subscriber.wait_subscribed(10s));
  auto client = mqtt::MqttOutput::create(tls_client(broker.tls_port(), strangers.ca_file())).value();
  client->start();
  // Several attempts at the client's back-off, none admitted.
  REQUIRE(testing::wait_for([&] { return !client->status().reason.empty(); }, 10s));
  std::this_thread::sleep_for(500ms);
  const auto status = client->status();
  CHECK_FALSE(status.connected);
  INFO("reason: " << status.reason);
  CHECK(status.reason.find("mqtts://127.0.0.1:" + std::to_string(broker.tls_port())) != std::string::npos);
  CHECK(status.reason.find("TLS error") != std::string::npos);
  CHECK(status.reason.find("mqtt.ca_file") != std::string::npos);
  for (std::uint64_t i = 0; i < 10; ++i)
    client->offer(output::DocumentKind::detection, testing::detection_document("tls1", i));
  std::this_thread::sleep_for(300ms);
  CHECK(testing::seqs_on(subscriber.messages(), "/detection").empty());
  client->stop();
}

TEST_CASE("mqtts: a broker that requires a client certificate admits the client with cert_file and key_file",
          "[mqtt][broker][tls]") {
  testing::TestCertificates certificates;
  testing::MosquittoBroker broker(std::nullopt,
                                  testing::BrokerTls{certificates.ca_file(), certificates.server_cert(),
                                                     certificates.server_key(), true});
  testing::MqttCollector subscriber(broker.port(), "tls1");
  REQUIRE(subscriber.wait_subscribed(10s));

  auto options = tls_client(broker.tls_port(), certificates.ca_file());
  {
    // Without one, the handshake fails, again and again, and nothing gets through.
    auto without = mqtt::MqttOutput::create(options).value();
    without->start();
    REQUIRE(testing::wait_for([&] { return !without->status().reason.empty(); }, 10s));
    std::this_thread::sleep_for(300ms);
    CHECK_FALSE(without->status().connected);
    without->stop();
  }
  options.broker.cert_file = certificates.client_cert();
  options.broker.key_file = certificates.client_key();
  auto with = mqtt::MqttOutput::create(options).value();
  with->start();
  deliver_through(*with, subscriber);
  with->stop();
}
