// The encoder's text against the contract, read back with nlohmann (not with our own parser).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "output/message_fixtures.hpp"
#include "ugvwatch/output/datagram_encoder.hpp"
#include "ugvwatch/output/datagram_parser.hpp"

using namespace ugvwatch;
using namespace ugvwatch::output;
using nlohmann::ordered_json;

namespace {

ordered_json parsed(std::string_view text) {
  return ordered_json::parse(text);
}

std::vector<std::string> keys(const ordered_json& object) {
  std::vector<std::string> names;
  for (const auto& item : object.items()) names.push_back(item.key());
  return names;
}

}  // namespace

TEST_CASE("output: detection datagram has the contract's fields, order and types", "[output][encoder]") {
  DatagramEncoder encoder;
  const auto message = testing::contract_detection();
  const auto text = encoder.encode(message);
  REQUIRE(text.ok());
  const auto json = parsed(*text);

  CHECK(keys(json) == std::vector<std::string>{"v", "type", "node", "seq", "stamp_ns", "sent_ns", "fusion",
                                               "alarm", "humans"});
  CHECK(json["v"].is_number_unsigned());
  CHECK(json["v"] == 1);
  CHECK(json["type"] == "detection");
  CHECK(json["node"] == "ugv1");
  CHECK(json["seq"].is_number_unsigned());
  CHECK(json["seq"] == 1234);
  CHECK(json["stamp_ns"].get<std::int64_t>() == 1765700000123456789);
  CHECK(json["sent_ns"].get<std::int64_t>() == 1765700000125000000);
  CHECK(json["fusion"] == "mean");
  CHECK(json["alarm"].is_boolean());
  CHECK(json["alarm"] == true);
  REQUIRE(json["humans"].is_array());
  REQUIRE(json["humans"].size() == 1);

  const auto& h = json["humans"][0];
  CHECK(keys(h) == std::vector<std::string>{"id", "x", "y", "range", "bearing_deg", "p_laser", "p_camera",
                                            "p", "in_camera"});
  CHECK(h["id"] == 7);
  // The contract's example: x 6.40, y 1.92, range 6.68, bearing 16.7.
  CHECK(h["x"].get<double>() == Approx(6.40).margin(1e-9));
  CHECK(h["y"].get<double>() == Approx(1.92).margin(1e-9));
  CHECK(h["range"].get<double>() == Approx(6.68).margin(1e-9));
  CHECK(h["bearing_deg"].get<double>() == Approx(16.7).margin(1e-9));
  CHECK(h["p_laser"].get<double>() == Approx(0.81).margin(1e-9));
  CHECK(h["p_camera"].get<double>() == Approx(0.93).margin(1e-9));
  CHECK(h["p"].get<double>() == Approx(0.87).margin(1e-9));
  CHECK(h["in_camera"] == true);
  CHECK(text->find("\"truncated\"") == std::string_view::npos);
  // Fixed decimals as documented.
  CHECK(text->find(R"("x":6.40,"y":1.92,"range":6.68,"bearing_deg":16.7,"p_laser":0.810)") !=
        std::string_view::npos);
}

TEST_CASE("output: heartbeat datagram has the contract's fields, order and types", "[output][encoder]") {
  DatagramEncoder encoder;
  auto message = testing::contract_heartbeat();
  const auto text = encoder.encode(message);
  REQUIRE(text.ok());
  const auto json = parsed(*text);
  CHECK(keys(json) == std::vector<std::string>{"v", "type", "node", "seq", "sent_ns", "laser", "camera",
                                               "scans_hz", "frames_hz", "cycles_hz", "dropped_scans",
                                               "dropped_frames", "latency_ms_p99"});
  CHECK(json["v"] == 1);
  CHECK(json["type"] == "heartbeat");
  CHECK(json["seq"] == 1235);
  CHECK(json["sent_ns"].get<std::int64_t>() == 1765700001000000000);
  CHECK(json["laser"] == "ok");
  CHECK(json["camera"] == "ok");
  CHECK(json["scans_hz"].get<double>() == 40.0);
  CHECK(json["frames_hz"].get<double>() == 60.0);
  CHECK(json["cycles_hz"].get<double>() == 40.0);
  CHECK(json["dropped_scans"].is_number_unsigned());
  CHECK(json["dropped_scans"] == 0);
  CHECK(json["dropped_frames"] == 3);
  CHECK(json["latency_ms_p99"].get<double>() == Approx(6.2).margin(1e-9));

  SECTION("the additions of this version come after the contract's fields") {
    message.laser = SensorState::stale;
    message.camera = SensorState::off;
    message.shedding = true;
    message.uptime_s = 12.25;
    message.send_errors = 4;
    const auto more = parsed(*encoder.encode(message));
    const auto names = keys(more);
    REQUIRE(names.size() == 16);
    CHECK(std::vector<std::string>(names.end() - 3, names.end()) ==
          std::vector<std::string>{"shedding", "uptime_s", "send_errors"});
    CHECK(more["laser"] == "stale");
    CHECK(more["camera"] == "off");
    CHECK(more["shedding"] == true);
    CHECK(more["uptime_s"].get<double>() == Approx(12.2).margin(0.051));
    CHECK(more["send_errors"] == 4);
  }
}

TEST_CASE("output: camera_reason is written only when set and read back escaped", "[output][encoder]") {
  DatagramEncoder encoder;
  auto message = testing::contract_heartbeat();
  CHECK_FALSE(parsed(*encoder.encode(message)).contains("camera_reason"));

  message.camera = SensorState::down;
  message.camera_reason = "frame 2048x2048, calibration is for 4000x3000 \"cam\"";
  const auto text = encoder.encode(message);
  REQUIRE(text.ok());
  const auto json = parsed(*text);
  CHECK(keys(json).back() == "camera_reason");
  CHECK(json["camera_reason"] == *message.camera_reason);
  const auto back = parse_datagram(*text);
  REQUIRE(back.ok());
  CHECK(std::get<HeartbeatMessage>(*back).camera_reason == message.camera_reason);

  // Like every text field: not empty.
  message.camera_reason = "";
  REQUIRE_FALSE(encoder.encode(message).ok());
  CHECK_THAT(encoder.encode(message).error().message, Catch::Contains("camera_reason"));
}

TEST_CASE("output: p_camera is null when the camera did not see the human", "[output][encoder]") {
  DatagramEncoder encoder;
  auto message = testing::contract_detection();
  message.humans[0].p_camera.reset();
  message.humans[0].in_camera = false;
  message.humans[0].p = message.humans[0].p_laser;
  const auto json = parsed(*encoder.encode(message));
  const auto& h = json["humans"][0];
  REQUIRE(h.contains("p_camera"));
  CHECK(h["p_camera"].is_null());
  CHECK(h["in_camera"] == false);
  CHECK(h["p"].get<double>() == Approx(0.81).margin(1e-9));
}

TEST_CASE("output: velocities are written only with tracking", "[output][encoder]") {
  DatagramEncoder encoder;
  auto message = testing::contract_detection();
  CHECK_FALSE(parsed(*encoder.encode(message))["humans"][0].contains("vx"));
  message.humans[0].vx = 0.5;
  message.humans[0].vy = -0.25;
  const auto h = parsed(*encoder.encode(message))["humans"][0];
  CHECK(keys(h).back() == "vy");
  CHECK(h["vx"].get<double>() == Approx(0.5).margin(1e-9));
  CHECK(h["vy"].get<double>() == Approx(-0.25).margin(0.0051));
}

TEST_CASE("output: humans are ordered nearest first", "[output][encoder]") {
  DatagramEncoder encoder;
  auto message = testing::contract_detection();
  message.humans = {testing::human_at(1, 9.0, 0.0), testing::human_at(2, 1.0, -1.0),
                    testing::human_at(3, 4.0, 3.0)};
  const auto json = parsed(*encoder.encode(message));
  REQUIRE(json["humans"].size() == 3);
  CHECK(json["humans"][0]["id"] == 2);
  CHECK(json["humans"][1]["id"] == 3);
  CHECK(json["humans"][2]["id"] == 1);
}

TEST_CASE("output: too many humans are cut at 1400 bytes, keeping the nearest", "[output][encoder]") {
  DatagramEncoder encoder;
  auto message = testing::contract_detection();
  message.humans.clear();
  // 40 humans at ranges 40, 39, ..., 1 m (ids 0..39): the farthest come first in the input.
  for (std::uint64_t i = 0; i < 40; ++i)
    message.humans.push_back(testing::human_at(i, static_cast<double>(40 - i), 0.0));
  const auto text = encoder.encode(message);
  REQUIRE(text.ok());
  CHECK(text->size() <= max_datagram_bytes);
  const auto json = parsed(*text);
  REQUIRE(json.contains("truncated"));
  CHECK(json["truncated"] == true);
  const auto kept = json["humans"].size();
  REQUIRE(kept > 0);
  REQUIRE(kept < 40);
  CHECK(encoder.humans_left_out() == 40 - kept);
  // The nearest `kept` humans: ranges 1, 2, ..., kept m, that is ids 39, 38, ...
  for (std::size_t k = 0; k < kept; ++k) {
    INFO("human " << k);
    CHECK(json["humans"][k]["id"] == 39 - k);
    CHECK(json["humans"][k]["range"].get<double>() == Approx(static_cast<double>(k + 1)).margin(1e-9));
  }
  // The cut is at the limit, not earlier: the `kept` nearest fit whole, one more does not.
  auto nearest = message;
  nearest.humans.assign(message.humans.end() - static_cast<std::ptrdiff_t>(kept), message.humans.end());
  CHECK_FALSE(parsed(*encoder.encode(nearest)).contains("truncated"));
  nearest.humans.insert(nearest.humans.begin(), message.humans[39 - kept]);
  CHECK(parsed(*encoder.encode(nearest)).contains("truncated"));
}

TEST_CASE("output: humans that exactly fit are not marked truncated", "[output][encoder]") {
  DatagramEncoder encoder;
  auto message = testing::contract_detection();
  message.humans.clear();
  // Grow the list until it no longer fits; the list before that must come out whole and unmarked.
  std::size_t whole = 0;
  for (std::uint64_t n = 1; n < 60; ++n) {
    message.humans.push_back(testing::human_at(n, static_cast<double>(n), 1.0));
    const auto json = parsed(*encoder.encode(message));
    if (json.contains("truncated")) break;
    CHECK(json["humans"].size() == n);
    whole = n;
  }
  CHECK(whole > 5);
  CHECK(whole < 59);
}

TEST_CASE("output: the encoder refuses numbers JSON cannot carry and names the field", "[output][encoder]") {
  DatagramEncoder encoder;
  auto message = testing::contract_detection();
  message.humans.push_back(testing::human_at(8, 2.0, 0.0));
  SECTION("NaN coordinate") {
    message.humans[1].y = std::numeric_limits<double>::quiet_NaN();
    const auto result = encoder.encode(message);
    REQUIRE_FALSE(result.ok());
    CHECK(result.error().message.starts_with("humans[1].y: "));
  }
  SECTION("probability above 1") {
    message.humans[0].p_camera = 1.5;
    const auto result = encoder.encode(message);
    REQUIRE_FALSE(result.ok());
    CHECK(result.error().message.starts_with("humans[0].p_camera: "));
  }
  SECTION("infinite rate in a heartbeat") {
    auto heartbeat = testing::contract_heartbeat();
    heartbeat.frames_hz = std::numeric_limits<double>::infinity();
    const auto result = encoder.encode(heartbeat);
    REQUIRE_FALSE(result.ok());
    CHECK(result.error().message.starts_with("frames_hz: "));
  }
  SECTION("a node name too long for any datagram") {
    message.node = std::string(1500, 'n');
    const auto result = encoder.encode(message);
    REQUIRE_FALSE(result.ok());
    CHECK(result.error().message.starts_with("node: "));
  }
}

TEST_CASE("output: strings are escaped", "[output][encoder]") {
  DatagramEncoder encoder;
  auto message = testing::contract_heartbeat();
  message.node = "a\"b\\c\x01";
  const auto json = parsed(*encoder.encode(message));
  CHECK(json["node"] == "a\"b\\c\x01");
  message.node = "bad \xff utf-8";
  CHECK_FALSE(encoder.encode(message).ok());
}

TEST_CASE("output: the encoder reuses its buffer", "[output][encoder]") {
  DatagramEncoder encoder;
  auto message = testing::contract_detection();
  for (std::uint64_t i = 0; i < 30; ++i)
    message.humans.push_back(testing::human_at(i, 1.0 + static_cast<double>(i), 0.5));
  const auto first = encoder.encode(message);
  REQUIRE(first.ok());
  const char* buffer = first->data();
  for (int i = 0; i < 100; ++i) {
    message.seq = static_cast<std::uint64_t>(i);
    const auto next = encoder.encode(message);
    REQUIRE(next.ok());
    CHECK(next->data() == buffer);
  }
  CHECK(encoder.encode(testing::contract_heartbeat())->data() == buffer);
}
