// The daemon's debug stream for `ugvwatch view` (docs/view.md, "A running daemon"): with
// view.stream set, every cycle of a live daemon on the simulated sensor reaches a loopback UDP
// receiver as the page's cycle message, numbered as its alarm datagram.
//
// Cost: about 3 s (the daemon's start and 80 cycles at 40 Hz).
#include <catch2/catch.hpp>
#include <map>
#include <nlohmann/json.hpp>

#include "daemon_rig.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

TEST_CASE("daemon: with view.stream set, every cycle goes to the debug stream, numbered as its datagram",
          "[daemon][view]") {
  testing::UdpCollector alarms;
  testing::DebugStreamCollector stream;
  sim::SimulatedSensor sensor({}, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_moving, 3));
  sensor.start();
  testing::DaemonThread d(
      {}, testing::daemon_config(sensor.port(), alarms.port(),
                                 {"alarm.send_empty=true", "view.stream=\"" + stream.address() + "\""}));
  d.start();
  const auto messages = alarms.collect_at_least(80, 2000ms, 20s);
  d.stop();
  std::vector<nlohmann::json> cycles;
  for (const auto& text : stream.take()) cycles.push_back(nlohmann::json::parse(text));

  std::map<std::uint64_t, output::DetectionMessage> sent;
  for (const auto& m : messages) {
    if (const auto* detection = std::get_if<output::DetectionMessage>(&m)) sent[detection->seq] = *detection;
  }
  REQUIRE(sent.size() >= 80);
  REQUIRE(cycles.size() >= sent.size());
  std::size_t matched = 0;
  std::size_t with_humans = 0;
  for (const auto& c : cycles) {
    REQUIRE(c["type"] == "cycle");
    CHECK(c["replay"].is_null());
    CHECK(c["frame"].is_null());  // laser only
    CHECK(c["points"].size() > 200);
    // send_empty: every cycle sent a datagram, and the stream names it.
    REQUIRE(c["seq"].is_number());
    const auto found = sent.find(c["seq"].get<std::uint64_t>());
    if (found == sent.end()) continue;  // sent before or after the collector's window
    ++matched;
    CHECK(c["stamp_ns"].get<std::int64_t>() == found->second.stamp_ns);
    // The same humans (the datagram lists them in its own order), with the same P.
    std::map<std::int64_t, double> shown;
    for (const auto& h : c["humans"]) shown[h["id"].get<std::int64_t>()] = h["p"].get<double>();
    REQUIRE(shown.size() == found->second.humans.size());
    for (const auto& h : found->second.humans) {
      const auto id = static_cast<std::int64_t>(h.id);
      REQUIRE(shown.count(id) == 1);
      CHECK(shown[id] == Approx(h.p).margin(0.001));
    }
    if (!found->second.humans.empty()) ++with_humans;
  }
  CHECK(matched == sent.size());  // no datagram without its debug message
  CHECK(with_humans > 0);
}
