// The [mqtt] section (docs/configuration.md, "[mqtt]"): off by default, the broker URL and the
// TLS and credential keys checked with the key and line of the mistake.
#include "test_support.hpp"
#include "ugvwatch/config/address.hpp"
#include "ugvwatch/config/changes.hpp"
#include "ugvwatch/config/load.hpp"

using namespace ugvwatch::config;
using ugvwatch::config::testing::line_of;
using ugvwatch::config::testing::only_error;
using ugvwatch::config::testing::where;

TEST_CASE("config: [mqtt] is off by default, with the contract's QoS", "[config][mqtt]") {
  const Config c;
  CHECK(c.mqtt.url.empty());
  CHECK(c.mqtt.qos_detection == 1);
  CHECK(c.mqtt.qos_heartbeat == 0);
  const auto parsed =
      parse_config("[mqtt]\nurl = \"mqtts://[::1]:8883\"\nca_file = \"/etc/ca.pem\"\n", "u.toml");
  REQUIRE(parsed.ok());
  CHECK(parsed.value().mqtt.url == "mqtts://[::1]:8883");
}

TEST_CASE("config: a broker URL is mqtt:// or mqtts:// with host and port", "[config][mqtt]") {
  const auto plain = parse_broker_url("mqtt://base.local:1883");
  REQUIRE(plain);
  CHECK_FALSE(plain.value().tls);
  CHECK(plain.value().endpoint.host == "base.local");
  CHECK(plain.value().endpoint.port == 1883);
  CHECK(parse_broker_url("mqtts://10.0.0.1:8883").value().tls);
  CHECK_FALSE(parse_broker_url("mqtt://10.0.0.1"));
  CHECK_FALSE(parse_broker_url("mqtt://10.0.0.1:1883/topic"));
  CHECK_FALSE(parse_broker_url("tcp://10.0.0.1:1883"));

  const std::string text = "[mqtt]\nqos_detection = 1\nurl = \"http://base:1883\"\n";
  const auto error = only_error(text);
  CHECK(error.where == where("ugvwatch.toml", line_of(text, "url")));
  CHECK(error.key == "mqtt.url");
  CHECK(error.message.find("unsupported scheme \"http\"") != std::string::npos);
}

TEST_CASE("config: [mqtt] ranges and the keys that need each other", "[config][mqtt]") {
  CHECK(only_error("[mqtt]\nqos_heartbeat = 3\n").key == "mqtt.qos_heartbeat");
  CHECK(only_error("[mqtt]\nkeepalive_s = 1\n").key == "mqtt.keepalive_s");

  const std::string password = "[mqtt]\nurl = \"mqtt://b:1883\"\npassword_file = \"pw\"\n";
  const auto no_user = only_error(password);
  CHECK(no_user.key == "mqtt.password_file");
  CHECK(no_user.where == where("ugvwatch.toml", line_of(password, "password_file")));

  const auto half_cert = only_error("[mqtt]\nurl = \"mqtts://b:8883\"\ncert_file = \"c.pem\"\n");
  CHECK(half_cert.key == "mqtt.cert_file");
  CHECK(half_cert.message.find("mqtt.key_file") != std::string::npos);

  const auto no_tls = only_error("[mqtt]\nurl = \"mqtt://b:1883\"\nca_file = \"ca.pem\"\n");
  CHECK(no_tls.key == "mqtt.ca_file");
  CHECK(no_tls.message.find("mqtts://") != std::string::npos);

  CHECK(only_error("[mqtt]\nreconnect_backoff_min_ms = 900\nreconnect_backoff_max_ms = 800\n").key ==
        "mqtt.reconnect_backoff_min_ms");
}

TEST_CASE("config: a change under [mqtt] restarts the MQTT client alone", "[config][mqtt]") {
  Config running;
  Config next = running;
  next.mqtt.url = "mqtt://127.0.0.1:1883";
  next.mqtt.qos_heartbeat = 1;
  const auto changes = compare_configs(running, next);
  REQUIRE(changes.changes.size() == 2);
  CHECK(changes.changes[0].key == "mqtt.url");
  CHECK(changes.changes[0].scope == ReloadScope::mqtt_client);
  CHECK(changes.affects(ReloadScope::mqtt_client));
  CHECK_FALSE(changes.affects(ReloadScope::output));
}
