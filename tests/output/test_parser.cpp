// The client-side parser: everything the encoder writes comes back equal (to the written
// precision), and every kind of bad datagram is refused with the field named.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "output/message_fixtures.hpp"
#include "ugvwatch/output/datagram_encoder.hpp"
#include "ugvwatch/output/datagram_parser.hpp"

using namespace ugvwatch;
using namespace ugvwatch::output;
using nlohmann::json;

namespace {

// The contract's example detection as JSON text, written by hand (not by our encoder).
json contract_detection_json() {
  return json::parse(R"({"v":1,"type":"detection","node":"ugv1","seq":1234,"stamp_ns":1765700000123456789,
    "sent_ns":1765700000125000000,"fusion":"mean","alarm":true,
    "humans":[{"id":7,"x":6.40,"y":1.92,"range":6.68,"bearing_deg":16.7,
               "p_laser":0.81,"p_camera":0.93,"p":0.87,"in_camera":true},
              {"id":9,"x":2.0,"y":-1.0,"range":2.24,"bearing_deg":-26.6,
               "p_laser":0.6,"p_camera":null,"p":0.6,"in_camera":false}]})");
}

json contract_heartbeat_json() {
  return json::parse(R"({"v":1,"type":"heartbeat","node":"ugv1","seq":1235,"sent_ns":1765700001000000000,
    "laser":"ok","camera":"stale","scans_hz":40.0,"frames_hz":60.0,"cycles_hz":40.0,
    "dropped_scans":0,"dropped_frames":3,"latency_ms_p99":6.2})");
}

std::string rejection(const json& datagram) {
  const auto result = parse_datagram(datagram.dump());
  if (result.ok()) return "(accepted)";
  return result.error().to_string();
}

}  // namespace

TEST_CASE("output: the contract's examples parse into typed messages", "[output][parser]") {
  const auto detection = parse_datagram(contract_detection_json().dump());
  REQUIRE(detection.ok());
  const auto& d = std::get<DetectionMessage>(*detection);
  CHECK(d.node == "ugv1");
  CHECK(d.seq == 1234);
  CHECK(d.stamp_ns == 1765700000123456789);
  CHECK(d.sent_ns == 1765700000125000000);
  CHECK(d.fusion == "mean");
  CHECK(d.alarm);
  CHECK_FALSE(d.truncated);
  REQUIRE(d.humans.size() == 2);
  CHECK(d.humans[0].id == 7);
  CHECK(d.humans[0].x == 6.40);
  CHECK(d.humans[0].bearing_deg == 16.7);
  CHECK(d.humans[0].p_camera == 0.93);
  CHECK(d.humans[0].in_camera);
  CHECK_FALSE(d.humans[1].p_camera.has_value());
  CHECK(d.humans[1].y == -1.0);
  CHECK_FALSE(d.humans[1].vx.has_value());

  const auto heartbeat = parse_datagram(contract_heartbeat_json().dump());
  REQUIRE(heartbeat.ok());
  const auto& h = std::get<HeartbeatMessage>(*heartbeat);
  CHECK(h.seq == 1235);
  CHECK(h.laser == SensorState::ok);
  CHECK(h.camera == SensorState::stale);
  CHECK(h.frames_hz == 60.0);
  CHECK(h.dropped_frames == 3);
  CHECK(h.latency_ms_p99 == 6.2);
  CHECK_FALSE(h.shedding.has_value());
}

TEST_CASE("output: what the encoder writes, the parser reads back", "[output][parser]") {
  DatagramEncoder encoder;
  auto detection = testing::contract_detection();
  detection.humans.push_back(testing::human_at(3, 1.25, -0.5));
  detection.humans.back().p_camera.reset();
  detection.humans.back().vx = 0.75;
  detection.humans.back().vy = -1.5;
  const auto parsed = parse_datagram(*encoder.encode(detection));
  REQUIRE(parsed.ok());
  const auto& d = std::get<DetectionMessage>(*parsed);
  REQUIRE(d.humans.size() == 2);
  // Nearest first: the human at 1.35 m comes before the one at 6.68 m.
  CHECK(d.humans[0].id == 3);
  CHECK(d.humans[0].x == Approx(1.25).margin(0.005));
  CHECK(d.humans[0].range == Approx(std::hypot(1.25, 0.5)).margin(0.005));
  CHECK_FALSE(d.humans[0].p_camera.has_value());
  CHECK(d.humans[0].vx == Approx(0.75).margin(0.005));
  CHECK(d.humans[0].vy == Approx(-1.5).margin(0.005));
  CHECK(d.humans[1].id == 7);
  CHECK(d.seq == detection.seq);
  CHECK(d.stamp_ns == detection.stamp_ns);

  auto heartbeat = testing::contract_heartbeat();
  heartbeat.shedding = false;
  heartbeat.uptime_s = 3600.0;
  const auto back = parse_datagram(*encoder.encode(heartbeat));
  REQUIRE(back.ok());
  const auto& h = std::get<HeartbeatMessage>(*back);
  CHECK(h.shedding == false);
  CHECK(h.uptime_s == 3600.0);
  CHECK(h.laser == heartbeat.laser);
  CHECK(h.dropped_frames == heartbeat.dropped_frames);
  CHECK_FALSE(h.mqtt.has_value());  // absent when MQTT is off

  // The fleet output's state (docs/mqtt.md).
  heartbeat.mqtt = ugvwatch::SensorState::down;
  heartbeat.mqtt_reason = "cannot connect to mqtt://10.0.0.1:1883: Connection refused";
  heartbeat.mqtt_dropped = 42;
  const auto with_mqtt = parse_datagram(*encoder.encode(heartbeat));
  REQUIRE(with_mqtt.ok());
  const auto& m = std::get<HeartbeatMessage>(*with_mqtt);
  CHECK(m.mqtt == ugvwatch::SensorState::down);
  CHECK(m.mqtt_reason == heartbeat.mqtt_reason);
  CHECK(m.mqtt_dropped == 42u);
}

TEST_CASE("output: unknown fields are ignored, as the contract requires", "[output][parser]") {
  auto datagram = contract_detection_json();
  datagram["weather"] = "rain";
  datagram["humans"][0]["height_m"] = 1.8;
  datagram["humans"][1]["pose"] = json::object({{"sitting", true}});
  const auto result = parse_datagram(datagram.dump());
  REQUIRE(result.ok());
  CHECK(std::get<DetectionMessage>(*result).humans.size() == 2);

  auto heartbeat = contract_heartbeat_json();
  heartbeat["battery_v"] = 24.1;
  CHECK(parse_datagram(heartbeat.dump()).ok());
}

TEST_CASE("output: each kind of bad datagram is refused with the field named", "[output][parser]") {
  SECTION("wrong types") {
    auto d = contract_detection_json();
    d["humans"][1]["p"] = "high";
    CHECK(rejection(d) == "humans[1].p: not a number");
    d = contract_detection_json();
    d["seq"] = -1;
    CHECK(rejection(d) == "seq: not a non-negative integer");
    d = contract_detection_json();
    d["seq"] = 12.5;
    CHECK(rejection(d) == "seq: not a non-negative integer");
    d = contract_detection_json();
    d["alarm"] = 1;
    CHECK(rejection(d) == "alarm: not true or false");
    d = contract_detection_json();
    d["humans"] = json::object();
    CHECK(rejection(d) == "humans: not an array");
    d = contract_detection_json();
    d["humans"][0] = 7;
    CHECK(rejection(d) == "humans[0]: not an object");
    d = contract_detection_json();
    d["node"] = 1;
    CHECK(rejection(d) == "node: not a string");
    d = contract_detection_json();
    d["stamp_ns"] = 1.5e18;
    CHECK(rejection(d).starts_with("stamp_ns: "));
    d = contract_detection_json();
    d["humans"][0]["in_camera"] = "yes";
    CHECK(rejection(d) == "humans[0].in_camera: not true or false");
    auto h = contract_heartbeat_json();
    h["dropped_frames"] = "3";
    CHECK(rejection(h) == "dropped_frames: not a non-negative integer");
    h = contract_heartbeat_json();
    h["laser"] = "fine";
    CHECK(rejection(h) == "laser: \"fine\" is not one of ok, stale, down, off");
  }
  SECTION("missing fields") {
    for (const char* field :
         {"v", "type", "node", "seq", "stamp_ns", "sent_ns", "fusion", "alarm", "humans"}) {
      auto d = contract_detection_json();
      d.erase(field);
      CHECK(rejection(d) == std::string(field) + ": missing");
    }
    for (const char* field :
         {"id", "x", "y", "range", "bearing_deg", "p_laser", "p_camera", "p", "in_camera"}) {
      auto d = contract_detection_json();
      d["humans"][1].erase(field);
      CHECK(rejection(d) == "humans[1]." + std::string(field) + ": missing");
    }
    for (const char* field : {"sent_ns", "laser", "camera", "scans_hz", "frames_hz", "cycles_hz",
                              "dropped_scans", "dropped_frames", "latency_ms_p99"}) {
      auto h = contract_heartbeat_json();
      h.erase(field);
      CHECK(rejection(h) == std::string(field) + ": missing");
    }
    auto d = contract_detection_json();
    d["humans"][0]["vx"] = 0.1;
    CHECK(rejection(d) == "humans[0].vy: missing (vx and vy come together)");
  }
  SECTION("values out of range") {
    auto d = contract_detection_json();
    d["humans"][0]["p_camera"] = 1.2;
    CHECK(rejection(d) == "humans[0].p_camera: 1.2 is not a probability in [0, 1]");
    d = contract_detection_json();
    d["humans"][1]["range"] = -3.0;
    CHECK(rejection(d) == "humans[1].range: -3 is negative");
    d = contract_detection_json();
    d["humans"][0]["bearing_deg"] = 270.0;
    CHECK(rejection(d) == "humans[0].bearing_deg: 270 is outside [-180, 180]");
    auto h = contract_heartbeat_json();
    h["scans_hz"] = -1;
    CHECK(rejection(h) == "scans_hz: -1 is negative");
  }
  SECTION("versions and types") {
    auto d = contract_detection_json();
    d["v"] = 2;
    CHECK(rejection(d) == "v: version 2 is not supported (this client reads version 1)");
    d["v"] = "1";
    CHECK(rejection(d) == "v: not a version number");
    d = contract_detection_json();
    d["type"] = "status";
    CHECK(rejection(d) == "type: \"status\" is neither \"detection\" nor \"heartbeat\"");
  }
}

TEST_CASE("output: garbage is refused, never a crash", "[output][parser]") {
  CHECK(parse_datagram("").error().to_string() == "datagram: empty");
  CHECK(parse_datagram("[1,2,3]").error().to_string() == "datagram: not a JSON object");
  CHECK(parse_datagram("\"ugv1\"").error().to_string() == "datagram: not a JSON object");
  CHECK(parse_datagram("{\"v\":1,").error().field == "datagram");
  CHECK(parse_datagram("hello").error().problem.starts_with("not JSON"));
  CHECK(parse_datagram(std::string_view("{\"v\":1\0}", 8)).error().to_string() ==
        "datagram: not JSON (a NUL byte at byte 7: binary data)");
  // JSON has no NaN or Infinity, and a number too large for a double cannot be read.
  CHECK(parse_datagram(R"({"v":1,"type":"heartbeat","scans_hz":NaN})").error().field == "datagram");
  auto h = contract_heartbeat_json().dump();
  h.replace(h.find("40.0"), 4, "1e999");
  CHECK(parse_datagram(h).error().to_string() == "datagram: not JSON (number overflow parsing '1e999')");
  // Larger than the contract allows.
  CHECK(parse_datagram(std::string(1401, ' ')).error().problem == "1401 bytes, more than the 1400 allowed");
  // Invalid UTF-8 in a string.
  auto d = contract_detection_json().dump();
  d.replace(d.find("ugv1"), 4, "ug\xff\xfe");
  CHECK(parse_datagram(d).error().field == "datagram");
  // Deep nesting within the size limit.
  CHECK(parse_datagram(std::string(700, '[') + std::string(700, ']')).error().to_string() ==
        "datagram: not a JSON object");

  // Random bytes, and the contract example with random bytes overwritten: refused or accepted,
  // but always an answer.
  std::mt19937 random(20131107);
  std::uniform_int_distribution<int> byte(0, 255);
  const auto example = contract_detection_json().dump();
  std::size_t accepted = 0;
  for (int round = 0; round < 3000; ++round) {
    std::string text = example;
    if (round % 2 == 0) {
      text.assign(static_cast<std::size_t>(1 + round % 300), '\0');
      for (auto& c : text) c = static_cast<char>(byte(random));
    } else {
      for (int k = 0; k < 3; ++k)
        text[static_cast<std::size_t>(byte(random)) % text.size()] = static_cast<char>(byte(random));
    }
    const auto result = parse_datagram(text);
    if (result.ok()) {
      ++accepted;
    } else {
      CHECK_FALSE(result.error().field.empty());
      CHECK_FALSE(result.error().problem.empty());
    }
  }
  CHECK(accepted < 3000);
}

TEST_CASE("output: the datagram's text in a refusal is escaped, as everything untrusted that is logged",
          "[output][parser][logs]") {
  // docs/reliability.md, "Logs": one escaping for sensor bytes, datagrams and camera strings.
  auto h = contract_heartbeat_json();
  h["laser"] = "\x1b[2Jok";
  CHECK(rejection(h) == "laser: \"\\x1b[2Jok\" is not one of ok, stale, down, off");
  h = contract_heartbeat_json();
  h["type"] =
      "\xc2\x9b"
      "31m";  // a C1 control, well-formed UTF-8 that a terminal still obeys
  CHECK(rejection(h) ==
        "type: \"\\xc2\\x9b"
        "31m\" is neither \"detection\" nor \"heartbeat\"");
  h = contract_heartbeat_json();
  h["type"] = std::string(100, 'x');
  CHECK(rejection(h) ==
        "type: \"" + std::string(40, 'x') + "\u2026(60 more)\" is neither \"detection\" nor \"heartbeat\"");
  // A token nlohmann quotes from the datagram when the JSON is not: no raw byte of it either.
  const auto refused = parse_datagram("{\"v\":\x82}").error().to_string();
  CHECK(refused.find("\\x82") != std::string::npos);
}
