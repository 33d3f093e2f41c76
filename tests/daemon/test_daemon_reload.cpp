// SIGHUP applies each change by its scope (docs/configuration.md, "Reload"): ugvwatchd as a
// process, a simulated Hokuyo over TCP, alarms over real UDP.
#include <algorithm>
#include <catch2/catch.hpp>
#include <csignal>
#include <map>

#include "daemon_rig.hpp"
#include "support/child_process.hpp"
#include "support/config_file.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/replay/laser_replay.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

using Sections = std::map<std::string, std::vector<std::string>>;

// The test's configuration: a laser-only daemon sending every cycle; `extra` adds or replaces lines.
std::string config_text(std::uint16_t laser_port, std::uint16_t alarm_port, const Sections& extra = {}) {
  Sections sections = {
      {"laser", {"address = \"tcp://127.0.0.1:" + std::to_string(laser_port) + "\""}},
      {"camera", {"backend = \"none\""}},
      {"fusion", {"rule = \"mean\"", "threshold = 0.5"}},
      {"alarm", {"destinations = [\"127.0.0.1:" + std::to_string(alarm_port) + "\"]", "send_empty = true"}},
      {"laser_model",
       {"path = \"" + testing::simulator_laser_model() + "\"",
        std::string("threshold = ") + testing::kSimulatorModelThreshold}},
  };
  for (const auto& [section, lines] : extra) {
    auto& into = sections[section];
    for (const auto& line : lines) {
      const auto key = line.substr(0, line.find(' '));
      std::erase_if(into, [&](const std::string& l) { return l.substr(0, l.find(' ')) == key; });
      into.push_back(line);
    }
  }
  std::string text;
  for (const auto& [section, lines] : sections) {
    text += "[" + section + "]\n";
    for (const auto& line : lines) text += line + "\n";
  }
  return text;
}

std::vector<output::DetectionMessage> detections(const std::vector<output::AlarmMessage>& messages) {
  std::vector<output::DetectionMessage> out;
  for (const auto& m : messages) {
    if (const auto* d = std::get_if<output::DetectionMessage>(&m)) out.push_back(*d);
  }
  return out;
}

std::vector<output::HeartbeatMessage> heartbeats(const std::vector<output::AlarmMessage>& messages) {
  std::vector<output::HeartbeatMessage> out;
  for (const auto& m : messages) {
    if (const auto* h = std::get_if<output::HeartbeatMessage>(&m)) out.push_back(*h);
  }
  return out;
}

std::uint64_t seq_of(const output::AlarmMessage& m) {
  return std::visit([](const auto& message) { return message.seq; }, m);
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// The longest pause between two consecutive detection datagrams, by the time each was sent.
std::int64_t longest_pause_ns(const std::vector<output::DetectionMessage>& stream) {
  std::int64_t longest = 0;
  for (std::size_t i = 1; i < stream.size(); ++i) longest = std::max(longest, stream[i].sent_ns - stream[i - 1].sent_ns);
  return longest;
}

struct Rig {
  testing::UdpCollector alarms;
  sim::SimulatedSensor sensor{{}, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_static, 2)};
  Rig() { sensor.start(); }
};

// ugvwatchd on the test's configuration file, streaming from the rig's sensor.
struct RunningDaemon {
  Rig rig;
  testing::ConfigFile file{config_text(rig.sensor.port(), rig.alarms.port())};
  testing::ChildProcess daemon{{UGVWATCH_DAEMON_PATH, "--config", file.path.string()}};

  // Whether it came up and streams.
  bool streaming() { return daemon.started() && daemon.wait_for_stderr("streaming steps", 10s); }
  // The file rewritten with `extra`, then SIGHUP.
  void reload(const Sections& extra) {
    file.write(config_text(rig.sensor.port(), rig.alarms.port(), extra));
    ::kill(daemon.pid(), SIGHUP);
  }
  int stop() {
    ::kill(daemon.pid(), SIGTERM);
    return daemon.finish(5s);
  }
};

}  // namespace

TEST_CASE("reload: a live setting changes between two cycles, over the same laser connection",
          "[daemon][process][reload]") {
  RunningDaemon d;
  REQUIRE(d.streaming());
  const auto before = detections(d.rig.alarms.collect_at_least(21, 1000ms, 10s));
  REQUIRE(before.size() > 20);

  // Only fusion.threshold: nothing is rebuilt, nothing reconnects, not a cycle is lost.
  d.reload({{"fusion", {"threshold = 0.7"}}});
  const auto across = d.rig.alarms.collect_at_least(41, 1500ms, 10s);
  REQUIRE(d.daemon.wait_for_stderr("setting(s) applied", 5s));
  CHECK(d.daemon.err().find("reload: fusion.threshold 0.5 -> 0.7 (live)") != std::string::npos);
  const auto stream = detections(across);
  REQUIRE(stream.size() > 40);
  // Every datagram of the node, in order and none missing (detections and heartbeats share seq).
  for (std::size_t i = 1; i < across.size(); ++i) CHECK(seq_of(across[i]) == seq_of(across[i - 1]) + 1);
  // Every scan (25 ms apart) was processed, and the output never paused for 4 cycles.
  for (std::size_t i = 1; i < stream.size(); ++i) CHECK(stream[i].stamp_ns - stream[i - 1].stamp_ns < 100'000'000);
  CHECK(longest_pause_ns(stream) < 100'000'000);

  // laser_model.threshold judges the laser-only clusters from the next cycle on.
  const auto below = std::count_if(before.begin(), before.end(), [](const output::DetectionMessage& m) {
    return std::any_of(m.humans.begin(), m.humans.end(), [](const auto& h) { return h.p < 0.9; });
  });
  REQUIRE(below > 0);
  // keep_threshold with it: a cluster the hysteresis keeps needs 0.9 too (docs/laser.md).
  d.reload({{"fusion", {"threshold = 0.7"}}, {"laser_model", {"threshold = 0.9", "keep_threshold = 0.9"}}});
  REQUIRE(d.daemon.wait_for_stderr("reload: laser_model.threshold", 5s));
  d.rig.alarms.collect(200ms);
  const auto after = detections(d.rig.alarms.collect_at_least(21, 1000ms, 10s));
  REQUIRE(after.size() > 20);
  for (const auto& m : after) {
    for (const auto& h : m.humans) CHECK(h.p >= 0.9);
  }

  CHECK(occurrences(d.daemon.err(), "starting handshake") == 1);
  CHECK(d.rig.sensor.counters().connections == 1);
  CHECK(d.stop() == 0);
}

TEST_CASE("reload: a new laser address reconnects the laser alone, new destinations go on numbering",
          "[daemon][process][reload]") {
  RunningDaemon d;
  sim::SimulatedSensor other({}, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_static, 3));
  other.start();
  testing::UdpCollector moved;
  REQUIRE(d.streaming());
  const auto head = d.rig.alarms.collect_at_least(11, 500ms, 10s);
  REQUIRE(detections(head).size() > 10);

  const auto other_address = "127.0.0.1:" + std::to_string(other.port());
  d.file.write(config_text(other.port(), moved.port()));
  ::kill(d.daemon.pid(), SIGHUP);
  REQUIRE(d.daemon.wait_for_stderr("setting(s) applied", 5s));
  const auto tail = d.rig.alarms.collect(300ms);  // what was sent before the new socket took over
  REQUIRE(d.daemon.wait_for_stderr("laser " + other_address + ": streaming steps", 10s));
  const auto at_new = moved.collect(1000ms);
  REQUIRE(detections(at_new).size() > 20);
  CHECK(detections(d.rig.alarms.collect(300ms)).empty());
  // The numbering goes on where it was: the process did not restart.
  std::uint64_t last_old = 0;
  for (const auto* part : {&head, &tail}) {
    for (const auto& m : *part) last_old = std::max(last_old, seq_of(m));
  }
  CHECK(seq_of(at_new.front()) > last_old);

  // The first sensor has no client any more; the second has the one.
  const auto sent = d.rig.sensor.counters().scans_sent;
  std::this_thread::sleep_for(300ms);
  CHECK(d.rig.sensor.counters().scans_sent == sent);
  CHECK(other.counters().connections == 1);
  CHECK(occurrences(d.daemon.err(), "starting handshake") == 2);
  CHECK(d.stop() == 0);
}

TEST_CASE("reload: a change that cannot be built changes nothing, and the daemon goes on as it was",
          "[daemon][process][reload][fault]") {
  RunningDaemon d;
  REQUIRE(d.streaming());
  d.rig.alarms.collect(500ms);

  // A valid file whose model does not exist, with a live change beside it: none of it is applied.
  const testing::TempDir empty;
  const auto missing = (empty / "no-such-model.txt").string();
  d.reload({{"fusion", {"rule = \"max\""}}, {"laser_model", {"path = \"" + missing + "\""}}});
  REQUIRE(d.daemon.wait_for_stderr("reload failed", 5s));
  CHECK(d.daemon.err().find(missing) != std::string::npos);
  d.rig.alarms.collect(200ms);
  const auto after = d.rig.alarms.collect(1500ms);
  const auto stream = detections(after);
  REQUIRE(stream.size() > 40);
  for (const auto& m : stream) CHECK(m.fusion == "mean");
  const auto beats = heartbeats(after);
  REQUIRE_FALSE(beats.empty());
  REQUIRE(beats.back().laser_model);
  CHECK(fs::equivalent(*beats.back().laser_model, testing::simulator_laser_model()));
  CHECK(beats.back().laser == SensorState::ok);
  CHECK(occurrences(d.daemon.err(), "starting handshake") == 1);
  CHECK(d.stop() == 0);
}

TEST_CASE("reload: node.log_level applies at once, pipeline settings wait for a restart",
          "[daemon][process][reload]") {
  RunningDaemon d;
  REQUIRE(d.streaming());
  d.reload({{"node", {"log_level = \"warning\""}}});
  REQUIRE(d.daemon.wait_for_stderr("reload: node.log_level", 5s));
  // At warning, the next reload's info lines are gone and its warning is there.
  d.reload({{"node", {"log_level = \"warning\""}}, {"pipeline", {"scan_queue = 32"}}});
  REQUIRE(d.daemon.wait_for_stderr("pipeline.scan_queue cannot change while ugvwatchd runs", 5s));
  CHECK(d.daemon.err().find("reload: pipeline.scan_queue 64 -> 32") == std::string::npos);
  CHECK(detections(d.rig.alarms.collect_at_least(11, 500ms, 10s)).size() > 10);
  CHECK(occurrences(d.daemon.err(), "starting handshake") == 1);
  CHECK(d.stop() == 0);
}

TEST_CASE("reload: a recording started by SIGHUP holds the laser's conversation from its handshake",
          "[daemon][process][reload]") {
  const testing::TempDir tmp;
  const auto dir = tmp / "recording";
  RunningDaemon d;
  REQUIRE(d.streaming());
  d.reload({{"record", {"directory = \"" + dir.string() + "\""}}});
  REQUIRE(d.daemon.wait_for_stderr("setting(s) applied", 5s));
  CHECK(detections(d.rig.alarms.collect_at_least(21, 1500ms, 10s)).size() > 20);
  REQUIRE(d.stop() == 0);

  CHECK(d.rig.sensor.counters().connections == 2);
  auto replay = replay::LaserReplay::open(dir.string());
  REQUIRE(replay);
  std::size_t scans = 0;
  replay.value().run(0.0, [&](const Scan&) { ++scans; }, [] { return true; });
  CHECK(scans > 20);
}

TEST_CASE(
    "reload: view.stream set by SIGHUP starts the debug stream between two datagrams, and cleared it ends",
    "[daemon][process][reload][view]") {
  testing::DebugStreamCollector stream;
  const auto stream_port = std::to_string(stream.port());
  const auto stream_seqs = [&stream] {
    std::vector<std::uint64_t> seqs;
    const std::string prefix = R"({"type":"cycle","seq":)";
    for (const auto& text : stream.take()) {
      REQUIRE(text.starts_with(prefix));
      seqs.push_back(std::stoull(text.substr(prefix.size())));
    }
    return seqs;
  };
  RunningDaemon d;
  REQUIRE(d.streaming());
  d.rig.alarms.collect_at_least(10, 300ms, 10s);
  CHECK(stream_seqs().empty());  // off by default

  d.reload({{"view", {"stream = \"127.0.0.1:" + stream_port + "\""}}});
  REQUIRE(d.daemon.wait_for_stderr("setting(s) applied", 5s));
  CHECK(d.daemon.err().find("reload: view.stream \"\" -> \"127.0.0.1:" + stream_port + "\" (output)") !=
        std::string::npos);
  const auto across = detections(d.rig.alarms.collect_at_least(40, 1000ms, 10s));
  const auto streamed = stream_seqs();
  REQUIRE(streamed.size() > 20);
  REQUIRE_FALSE(across.empty());
  // Once the new stream runs, every detection datagram has its debug message, in order.
  const auto lo = std::max(streamed.front(), across.front().seq);
  const auto hi = std::min(streamed.back(), across.back().seq);
  std::vector<std::uint64_t> datagrams;
  for (const auto& m : across) {
    if (m.seq >= lo && m.seq <= hi) datagrams.push_back(m.seq);
  }
  std::vector<std::uint64_t> messages;
  std::copy_if(streamed.begin(), streamed.end(), std::back_inserter(messages),
               [&](std::uint64_t seq) { return seq >= lo && seq <= hi; });
  CHECK(datagrams.size() > 20);
  CHECK(messages == datagrams);

  d.reload({{"view", {"stream = \"\""}}});
  REQUIRE(d.daemon.wait_for_stderr("reload: view.stream \"127.0.0.1:" + stream_port + "\" -> \"\"", 5s));
  d.rig.alarms.collect_at_least(10, 500ms, 10s);  // the reload applied between two cycles by now
  stream_seqs();
  d.rig.alarms.collect(300ms);
  CHECK(stream_seqs().empty());
  CHECK(d.stop() == 0);
}
