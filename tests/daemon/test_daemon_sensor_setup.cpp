// ugvwatchd run as a new user runs it: the built binary with the shipped configuration, only the
// laser's address and the alarm destination set; against the UTM-30LX-EW and against another
// Hokuyo whose PP reports other steps (docs/reliability.md, "Sensor and model setup").
#include <zlib.h>

#include <array>
#include <catch2/catch.hpp>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "daemon_rig.hpp"
#include "support/child_process.hpp"
#include "support/real_laser_dir.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/evaluation/real_scans.hpp"
#include "ugvwatch/sim/scan_list_source.hpp"
#include "ugvwatch/sim/sensor_profile.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

// Computed here with zlib directly, not with the daemon's own digest function.
// Of the files one after the other.
std::string crc32_of(std::initializer_list<fs::path> paths) {
  std::string bytes;
  for (const auto& path : paths) {
    std::ifstream in(path, std::ios::binary);
    bytes.append(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const auto crc = ::crc32(::crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()),
                           static_cast<uInt>(bytes.size()));
  std::array<char, 9> text{};
  std::snprintf(text.data(), text.size(), "%08lx", static_cast<unsigned long>(crc));
  return text.data();
}

const std::string kShippedConfig = (fs::path(UGVWATCH_SOURCE_DIR) / "config" / "ugvwatch.toml").string();


std::unique_ptr<sim::SimulatedSensor> start_sensor(const hokuyo::SensorParameters& profile) {
  sim::SimulatedSensorOptions options;
  options.sensor = profile;
  auto sensor = std::make_unique<sim::SimulatedSensor>(
      options, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_static, 3, profile));
  sensor->start();
  return sensor;
}

// The real development recordings' people, served by a simulated sensor that presents their own
// scanner (PP: ARES 1024, AMIN 128, AMAX 895, 7.5 Hz): the shipped model is made for such scans.
// Empty when the recordings are not there.
std::unique_ptr<sim::SimulatedSensor> start_real_sensor() {
  const auto dir = testing::real_laser_test_dir();
  if (!dir) return nullptr;
  const auto file = evaluation::read_real_scans(*dir / "positive_1_extracted.jsonl.gz");
  std::vector<Scan> scans;
  for (const auto& s : file.scans) scans.push_back(s.scan);
  if (scans.empty()) return nullptr;
  const auto profile = sim::parameters_for_scans(scans[0].geometry, scans[0].ranges_mm.size(), 7.5, "URG-1024");
  if (!profile) return nullptr;
  sim::SimulatedSensorOptions options;
  options.sensor = *profile;
  auto sensor = std::make_unique<sim::SimulatedSensor>(
      options, std::make_unique<sim::ScanListSource>(std::move(scans), profile->first_step, true));
  sensor->start();
  return sensor;
}

std::vector<std::string> newcomer_command(std::uint16_t laser_port, std::uint16_t alarm_port,
                                          std::vector<std::string> more = {}) {
  std::vector<std::string> argv = {UGVWATCH_DAEMON_PATH,
                                   "--config",
                                   kShippedConfig,
                                   "--set",
                                   "laser.address=\"tcp://127.0.0.1:" + std::to_string(laser_port) + "\"",
                                   "--set",
                                   "alarm.destinations=[\"127.0.0.1:" + std::to_string(alarm_port) + "\"]"};
  for (auto& m : more) {
    argv.push_back("--set");
    argv.push_back(std::move(m));
  }
  return argv;
}

template <typename T>
std::vector<T> only(const std::vector<output::AlarmMessage>& messages) {
  std::vector<T> out;
  for (const auto& m : messages)
    if (const auto* t = std::get_if<T>(&m)) out.push_back(*t);
  return out;
}

}  // namespace

TEST_CASE("ugvwatchd from the build tree with the shipped config finds its model and names it",
          "[daemon][process]") {
  auto real = start_real_sensor();
  const bool have_real = real != nullptr;
  if (!have_real) WARN("real laser recordings not found: set UGVWATCH_REAL_LASER_DIR; detections not checked");
  auto sensor = have_real ? std::move(real) : start_sensor(sim::utm30lx_ew_parameters());
  testing::UdpCollector alarms;
  testing::ChildProcess daemon(newcomer_command(sensor->port(), alarms.port()));
  REQUIRE(daemon.started());
  const auto messages = alarms.collect(8000ms);
  const auto detections = only<output::DetectionMessage>(messages);
  const auto heartbeats = only<output::HeartbeatMessage>(messages);
  // Labelled people in every scan, 7.5 scans a second, about 55 scans after the start: the shipped
  // model at its threshold finds the person from about the 25th scan on (0.95 of these legs over
  // the recording), so in a third of them at least.
  if (have_real) CHECK(detections.size() >= 10);
  REQUIRE_FALSE(heartbeats.empty());
  const auto& hb = heartbeats.back();
  CHECK(hb.laser == SensorState::ok);
  CHECK_FALSE(hb.laser_reason);
  REQUIRE(hb.laser_model);
  // The build tree's copy: build/share/ugvwatch/ beside build/bin/; the digest covers the ensemble
  // file and its members.
  const auto share = (fs::path(UGVWATCH_DAEMON_PATH).parent_path().parent_path() / "share" / "ugvwatch").lexically_normal();
  const auto expected = share / "laser-ensemble.txt";
  CHECK(fs::equivalent(*hb.laser_model, expected));
  REQUIRE(hb.laser_model_crc32);
  CHECK(*hb.laser_model_crc32 == crc32_of({expected, share / "laser-model.txt", share / "laser-cnn-cluster.cnn"}));
  ::kill(daemon.pid(), SIGTERM);
  CHECK(daemon.finish(5s) == 0);
  CHECK(daemon.err().find("laser model: " + expected.string() + " (ensemble(boosted 0.5, cnn-cluster 0.5), crc32 " +
                          *hb.laser_model_crc32 + ")") !=
        std::string::npos);
}

TEST_CASE("ugvwatchd: a laser_model.path that is set must exist, the error names it", "[daemon][process]") {
  auto sensor = start_sensor(sim::utm30lx_ew_parameters());
  testing::UdpCollector alarms;
  const testing::TempDir empty;
  const auto missing = (empty / "no-such-model.txt").string();
  testing::ChildProcess daemon(
      newcomer_command(sensor->port(), alarms.port(), {"laser_model.path=\"" + missing + "\""}));
  CHECK(daemon.finish(10s) == 1);
  CHECK(daemon.err().find("laser_model.path: " + missing + ": cannot open for reading") != std::string::npos);
}

TEST_CASE("ugvwatchd streams from a 1024-step Hokuyo (PP: AMIN 128, AMAX 895) with the default steps",
          "[daemon][process]") {
  // The real recordings come from such a scanner; without them, a simulated scene as it sees it.
  auto real = start_real_sensor();
  const bool have_real = real != nullptr;
  auto sensor = have_real ? std::move(real) : start_sensor(sim::steps_1024_parameters());
  testing::UdpCollector alarms;
  testing::ChildProcess daemon(newcomer_command(sensor->port(), alarms.port(), {"alarm.send_empty=true"}));
  REQUIRE(daemon.started());
  const auto messages = alarms.collect(6000ms);
  const auto detections = only<output::DetectionMessage>(messages);
  // 7.5 Hz for about 6 s, less the start.
  CHECK(detections.size() >= 24);
  std::size_t humans = 0;
  for (const auto& d : detections) humans += d.humans.size();
  // People in every scan of the recording; the shipped model, at its threshold, finds the first
  // of them from about the 25th scan on.
  if (have_real) CHECK(humans > 0);
  const auto heartbeats = only<output::HeartbeatMessage>(messages);
  REQUIRE_FALSE(heartbeats.empty());
  CHECK(heartbeats.back().laser == SensorState::ok);
  ::kill(daemon.pid(), SIGTERM);
  CHECK(daemon.finish(5s) == 0);
  CHECK(daemon.err().find("streaming steps 128..895 of the ") != std::string::npos);
}

TEST_CASE(
    "ugvwatchd: steps outside the sensor's PP range: one clear error, laser down with the reason, alive",
    "[daemon][process][fault]") {
  auto sensor = start_sensor(sim::steps_1024_parameters());
  testing::UdpCollector alarms;
  testing::ChildProcess daemon(
      newcomer_command(sensor->port(), alarms.port(),
                       {"laser.first_step=0", "laser.last_step=1080", "alarm.heartbeat_hz=5.0"}));
  REQUIRE(daemon.started());
  const auto messages = alarms.collect(2500ms);
  CHECK(only<output::DetectionMessage>(messages).empty());
  const auto heartbeats = only<output::HeartbeatMessage>(messages);
  REQUIRE(heartbeats.size() >= 5);
  const auto& hb = heartbeats.back();
  CHECK(hb.laser == SensorState::down);
  REQUIRE(hb.laser_reason);
  CHECK_THAT(*hb.laser_reason,
             Catch::Contains("steps 0..1080 requested") && Catch::Contains("AMIN 128, AMAX 895"));
  // Retried at the slowest back-off, not in a tight loop: one handshake so far in 2.5 s.
  CHECK(sensor->counters().connections == 1);
  ::kill(daemon.pid(), SIGTERM);
  CHECK(daemon.finish(5s) == 0);
}
