// Faults injected into a running daemon over real sockets: a sensor that stalls, reboots, drops
// the connection or sends garbage and dribbles its replies; an alarm destination nobody listens
// on; a recorder whose disk fills up. For each: the daemon keeps running, its heartbeat (sent at
// 10 Hz here, to sample the states finely) tells the truth, it recovers by itself, and nothing it
// recorded before the fault is lost.
#include <sys/resource.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <set>

#include "daemon_rig.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/replay/laser_replay.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

struct Run {
  std::vector<output::HeartbeatMessage> heartbeats;
  std::vector<output::DetectionMessage> detections;
};

Run split(const std::vector<output::AlarmMessage>& messages) {
  Run run;
  for (const auto& m : messages) {
    if (const auto* hb = std::get_if<output::HeartbeatMessage>(&m)) run.heartbeats.push_back(*hb);
    else run.detections.push_back(std::get<output::DetectionMessage>(m));
  }
  return run;
}

// The laser states the heartbeats reported, in order, with repeats collapsed.
std::vector<SensorState> laser_states(const Run& run) {
  std::vector<SensorState> states;
  for (const auto& hb : run.heartbeats) {
    if (states.empty() || states.back() != hb.laser) states.push_back(hb.laser);
  }
  return states;
}

// The longest silence between consecutive detection datagrams (one per cycle with send_empty).
std::int64_t longest_gap_ns(const Run& run) {
  std::int64_t gap = 0;
  for (std::size_t i = 1; i < run.detections.size(); ++i)
    gap = std::max(gap, run.detections[i].stamp_ns - run.detections[i - 1].stamp_ns);
  return gap;
}

std::set<std::int64_t> recorded_scan_stamps(const fs::path& dir) {
  auto replay = replay::LaserReplay::open(dir);
  if (!replay) throw std::runtime_error(replay.error().message);
  std::set<std::int64_t> stamps;
  while (const Scan* s = replay.value().next_scan()) stamps.insert(s->host_ns);
  return stamps;
}

std::vector<std::string> fault_config(std::vector<std::string> extra = {}) {
  std::vector<std::string> sets = {"alarm.send_empty=true", "alarm.heartbeat_hz=10.0"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return sets;
}

}  // namespace

TEST_CASE("daemon faults: a sensor that stalls goes stale, then down, and streams again by itself",
          "[daemon][fault]") {
  const testing::TempDir tmp;
  const auto recording = tmp / "recording";
  testing::UdpCollector alarms;
  sim::SimulatedSensorOptions sensor_options;
  sensor_options.faults.stall_after = 60;  // 1.5 s into each connection
  sensor_options.faults.stall_ms = 2500;
  sim::SimulatedSensor sensor(sensor_options, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_static, 3));
  sensor.start();
  testing::DaemonThread daemon(
      {}, testing::daemon_config(sensor.port(), alarms.port(),
                                 fault_config({"record.directory=\"" + recording.string() + "\""})));
  daemon.start();
  const auto run = split(alarms.collect(7s));
  CHECK(daemon.stop() == 0);

  // ok while streaming, stale once no scan came for 0.5 s, ok again after the restart.
  const auto states = laser_states(run);
  INFO("laser states in the heartbeats: " << states.size());
  const auto stale = std::find(states.begin(), states.end(), SensorState::stale);
  REQUIRE(stale != states.end());
  CHECK(std::find(states.begin(), stale, SensorState::ok) != stale);
  CHECK(std::find(stale, states.end(), SensorState::ok) != states.end());
  // Detections resumed after the stall: the last one is recent.
  REQUIRE_FALSE(run.detections.empty());
  CHECK(longest_gap_ns(run) >= 1'500'000'000);  // the stall itself
  const auto after_stall = std::count_if(run.detections.begin(), run.detections.end(), [&](const auto& d) {
    return d.stamp_ns > run.detections.front().stamp_ns + 4'000'000'000;
  });
  CHECK(after_stall >= 20);
  // Every scan the daemon processed, before and after the stall, is in the recording.
  const auto recorded = recorded_scan_stamps(recording);
  for (const auto& d : run.detections) CHECK(recorded.count(d.stamp_ns) == 1);
}

TEST_CASE("daemon faults: reboots, dropped connections, garbage and dribbled replies do not stop the stream",
          "[daemon][fault]") {
  testing::UdpCollector alarms;
  sim::SimulatedSensorOptions sensor_options;
  sensor_options.faults.reboot_after = 70;
  sensor_options.faults.disconnect_after = 0;
  sensor_options.faults.garbage_every = 7;
  sensor_options.faults.truncate_every = 11;
  sensor_options.faults.bad_checksum_every = 13;
  sensor_options.faults.split_writes = true;  // replies in small pieces with pauses (slowloris-like)
  sim::SimulatedSensor sensor(sensor_options, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_static, 3));
  sensor.start();
  testing::DaemonThread daemon({}, testing::daemon_config(sensor.port(), alarms.port(), fault_config()));
  daemon.start();
  const auto run = split(alarms.collect(8s));
  CHECK(daemon.stop() == 0);

  INFO("sensor reboots: " << sensor.counters().reboots << ", connections: " << sensor.counters().connections);
  CHECK(sensor.counters().reboots >= 2);
  CHECK(sensor.counters().connections >= 3);  // the driver came back after each reboot
  // Each reboot shows as the laser not ok in some heartbeat, and the stream is ok again after it
  // (the run may end during a later reboot, so the last heartbeat can be either).
  const auto states = laser_states(run);
  std::size_t recoveries = 0;
  for (std::size_t i = 1; i < states.size(); ++i) {
    if (states[i - 1] != SensorState::ok && states[i] == SensorState::ok) ++recoveries;
  }
  CHECK(recoveries >= 2);
  // Corrupted replies are dropped, never delivered: scans are counted as dropped, and the cycles
  // that ran are in order with increasing stamps across the reboots.
  CHECK(run.heartbeats.back().dropped_scans > 0);
  for (std::size_t i = 1; i < run.detections.size(); ++i) {
    CHECK(run.detections[i].stamp_ns > run.detections[i - 1].stamp_ns);
  }
  // Most of the 8 s at 40 Hz made it, despite every seventh reply being preceded by garbage.
  CHECK(run.detections.size() >= 150);
}

TEST_CASE("daemon faults: an alarm destination nobody listens on is counted, the others get everything",
          "[daemon][fault]") {
  testing::UdpCollector alarms;
  // A loopback port that is closed: bound, then released, so nobody listens on it.
  std::uint16_t closed_port = 0;
  {
    testing::UdpCollector taken;
    closed_port = taken.port();
  }
  sim::SimulatedSensor sensor({}, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_static, 3));
  sensor.start();
  auto config = testing::daemon_config(
      sensor.port(), alarms.port(),
      fault_config({"alarm.destinations=[\"127.0.0.1:" + std::to_string(closed_port) + "\", \"127.0.0.1:" +
                    std::to_string(alarms.port()) + "\"]"}));
  testing::DaemonThread daemon({}, config);
  daemon.start();
  const auto messages = alarms.collect(3s);
  CHECK(daemon.stop() == 0);

  REQUIRE(messages.size() > 50);
  std::uint64_t previous = 0;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    const auto seq = std::visit([](const auto& m) { return m.seq; }, messages[i]);
    if (i > 0) CHECK(seq == previous + 1);  // nothing missing at the destination that listens
    previous = seq;
  }
  const auto run = split(messages);
  REQUIRE(run.heartbeats.size() >= 5);
  // The refusals of the closed port are reported, and they grow as the daemon keeps sending.
  CHECK(run.heartbeats.back().send_errors.value_or(0) > 0);
  CHECK(run.heartbeats.back().send_errors.value_or(0) > run.heartbeats[run.heartbeats.size() / 2].send_errors.value_or(0));
}

TEST_CASE("daemon faults: a recorder whose disk fills up loses only what did not fit and says so",
          "[daemon][fault]") {
  const testing::TempDir tmp;
  const auto recording = tmp / "recording";
  testing::UdpCollector alarms;
  sim::SimulatedSensor sensor({}, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_static, 3));
  sensor.start();
  // A full disk, as the process sees it: writes beyond the file size limit fail with EFBIG
  // (SIGXFSZ ignored, as a daemon that must survive it does). 300 KB hold a few seconds of scans.
  struct rlimit saved {};
  REQUIRE(::getrlimit(RLIMIT_FSIZE, &saved) == 0);
  const auto previous_handler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit limited = saved;
  limited.rlim_cur = 300 * 1024;
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &limited) == 0);
  std::vector<output::AlarmMessage> messages;
  {
    testing::DaemonThread daemon(
        {}, testing::daemon_config(sensor.port(), alarms.port(),
                                   fault_config({"record.directory=\"" + recording.string() + "\"",
                                                 "record.fsync_interval_ms=100"})));
    daemon.start();
    messages = alarms.collect(6s);
    CHECK(daemon.stop() == 0);
  }
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &saved) == 0);
  std::signal(SIGXFSZ, previous_handler);

  const auto run = split(messages);
  REQUIRE_FALSE(run.heartbeats.empty());
  // The daemon kept detecting at full rate while the disk was full, and reported the loss.
  CHECK(run.detections.size() >= 200);
  CHECK(run.heartbeats.front().record_errors.value_or(1) == 0);
  CHECK(run.heartbeats.back().record_errors.value_or(0) > 0);
  CHECK(run.heartbeats.back().laser == SensorState::ok);
  // What was recorded reads back without a torn record, and holds the scans of the first seconds
  // in order: everything up to the moment the disk filled.
  const auto recorded = recorded_scan_stamps(recording);
  REQUIRE(recorded.size() >= 40);
  std::size_t before_fault = 0;
  for (const auto& d : run.detections) {
    if (d.stamp_ns <= *recorded.rbegin()) {
      ++before_fault;
      CHECK(recorded.count(d.stamp_ns) == 1);
    }
  }
  CHECK(before_fault >= 40);
  CHECK(before_fault < run.detections.size());  // the rest did not fit
}
