// The serial transport end to end, as processes: `ugvwatch sim --pty LINK` serving a simulated
// scanner on a pseudo-terminal behind a stable link, unplugged and back on a new pty, read by
// `ugvwatch scip-dump --laser serial://LINK` and by ugvwatchd with laser.address = serial://LINK
// (docs/design.md, "Serial transport").
#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <sstream>
#include <string>
#include <vector>

#include "daemon_rig.hpp"
#include "support/child_process.hpp"
#include "support/sim_process.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/sim/scene_scan_source.hpp"
#include "ugvwatch/sim/sensor_profile.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

const std::string kShippedConfig = (fs::path(UGVWATCH_SOURCE_DIR) / "config" / "ugvwatch.toml").string();

// `ugvwatch sim --pp` for sim::steps_1024_parameters(rpm): the same geometry, from one place.
std::string pp_flag(int rpm) {
  const auto p = sim::steps_1024_parameters(rpm);
  return "ARES=" + std::to_string(p.angular_resolution) + ",AMIN=" + std::to_string(p.first_step) +
         ",AMAX=" + std::to_string(p.last_step) + ",AFRT=" + std::to_string(p.front_step) +
         ",SCAN=" + std::to_string(p.rpm);
}

struct DumpedScan {
  std::int64_t device_ms = 0;
  std::int64_t host_ns = 0;
  int start = 0;
  std::vector<std::uint32_t> ranges;
};

// One scip-dump JSON line: the fields this test reads.
std::optional<DumpedScan> parse_line(const std::string& line) {
  DumpedScan scan;
  const auto number_after = [&](const std::string& key) -> std::optional<std::int64_t> {
    const auto at = line.find("\"" + key + "\":");
    if (at == std::string::npos) return std::nullopt;
    return std::stoll(line.substr(at + key.size() + 3));
  };
  const auto device = number_after("device_ms");
  const auto host = number_after("host_ns");
  const auto start = number_after("start");
  const auto ranges_at = line.find("\"ranges_mm\":[");
  if (!device || !host || !start || ranges_at == std::string::npos) return std::nullopt;
  scan.device_ms = *device;
  scan.host_ns = *host;
  scan.start = static_cast<int>(*start);
  std::istringstream in(line.substr(ranges_at + 13, line.find(']', ranges_at) - ranges_at - 13));
  std::string item;
  while (std::getline(in, item, ',')) scan.ranges.push_back(static_cast<std::uint32_t>(std::stoul(item)));
  return scan;
}

std::vector<DumpedScan> parse_dump(const std::string& out) {
  std::vector<DumpedScan> scans;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line))
    if (auto s = parse_line(line)) scans.push_back(std::move(*s));
  return scans;
}

template <typename T>
std::vector<T> only(const std::vector<output::AlarmMessage>& messages) {
  std::vector<T> out;
  for (const auto& m : messages)
    if (const auto* t = std::get_if<T>(&m)) out.push_back(*t);
  return out;
}

}  // namespace

TEST_CASE("scip-dump --laser serial://LINK: 300 scans of 768 steps as sent, through an unplug and a new pty",
          "[daemon][process][serial][fault]") {
  // The 1024-step geometry at 40 Hz (the hidden bar's 7.5 Hz takes 40 s for the same scans),
  // unplugged after 120 scans and back a second later on a new pty behind the same link.
  constexpr int kRpm = 2400;
  testing::PtySimProcess sim({"--pp", pp_flag(kRpm), "--disconnect-after", "120", "--replug-ms", "1000"});
  testing::ChildProcess dump({UGVWATCH_CLI_PATH, "scip-dump", "--laser", sim.address(), "--count", "300"});
  REQUIRE(dump.started());
  REQUIRE(dump.finish(40s) == 0);
  INFO(dump.err());
  const auto scans = parse_dump(dump.out());
  REQUIRE(scans.size() == 300);

  // Each scan's ranges are what the simulator rendered for it: its scene, seed 1, at its start.
  const auto sensor = sim::steps_1024_parameters(kRpm);
  sim::SceneScanSource source(sim::ScenarioKind::gym_static, 1, sensor);
  std::vector<std::uint32_t> ranges(static_cast<std::size_t>(sensor.last_step + 1));
  std::vector<std::uint32_t> intensities(ranges.size());
  const std::int64_t period_ms = 25;
  std::size_t matching = 0;
  for (const auto& s : scans) {
    CHECK(s.start == 128);
    REQUIRE(s.ranges.size() == 768);
    source.fill(static_cast<std::uint64_t>(s.device_ms / period_ms), ranges, intensities);
    if (std::equal(s.ranges.begin(), s.ranges.end(), ranges.begin() + 128)) ++matching;
  }
  CHECK(matching == scans.size());

  // Stamps: the sensor's scan k starts at its boot + k periods, so host_ns - device time is one
  // constant, before and after the replug; its spread is the stamps' error.
  std::vector<std::int64_t> offsets;
  for (const auto& s : scans) offsets.push_back(s.host_ns - s.device_ms * 1'000'000);
  auto sorted = offsets;
  std::sort(sorted.begin(), sorted.end());
  const auto median = sorted[sorted.size() / 2];
  std::vector<std::int64_t> deviations;
  for (const auto o : offsets) deviations.push_back(std::abs(o - median));
  std::sort(deviations.begin(), deviations.end());
  CHECK(deviations[deviations.size() / 2] < 1'000'000);
  CHECK(deviations.back() < 5'000'000);
  for (std::size_t i = 1; i < scans.size(); ++i) CHECK(scans[i].host_ns > scans[i - 1].host_ns);

  // Each unplug was seen and survived with one more open: after 120 scans, after 240, then 60 more.
  CHECK(dump.err().find("serial device hung up") != std::string::npos);
  // (A scan cut off by the hang-up may be lost: the kernel flushes a hung-up tty's input.)
  CHECK(dump.err().find("scip-dump: 300 scans printed, ") != std::string::npos);
  CHECK(dump.err().find(" dropped, 3 connections") != std::string::npos);
}

TEST_CASE("scip-dump --laser serial://: a missing device is named, and a bad address refused",
          "[daemon][process][serial]") {
  const testing::TempDir empty;
  const auto missing = (empty / "no-such-tty").string();
  testing::ChildProcess dump(
      {UGVWATCH_CLI_PATH, "scip-dump", "--laser", "serial://" + missing, "--count", "1", "--silence-limit", "1"});
  CHECK(dump.finish(10s) == 1);
  CHECK(dump.err().find("serial device " + missing + " is not there") != std::string::npos);

  testing::ChildProcess relative({UGVWATCH_CLI_PATH, "scip-dump", "--laser", "serial://ttyACM0"});
  CHECK(relative.finish(10s) == 2);
  CHECK(relative.err().find("expected serial:///dev/DEVICE") != std::string::npos);
}

TEST_CASE("scip-dump --laser serial://: a device another process holds is named as busy",
          "[daemon][process][serial][fault]") {
  testing::PtySimProcess sim;
  // The other process (this test) holds the scanner open, exclusively, as a terminal program or
  // ModemManager would.
  const int held = ::open(sim.link().c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  REQUIRE(held >= 0);
  REQUIRE(::ioctl(held, TIOCEXCL) == 0);
  std::vector<std::string> argv = {UGVWATCH_CLI_PATH, "scip-dump", "--laser", sim.address(), "--count", "1",
                                   "--silence-limit", "1"};
  const testing::TempDir copy_dir;
  if (::geteuid() == 0) {
    // Root may open an exclusive tty anyway: the reader runs as nobody, let through the
    // permissions (as a member of dialout would be) but not through TIOCEXCL; from a copy of
    // the binary, as the build tree may lie where nobody cannot reach.
    REQUIRE(::fchmod(held, 0666) == 0);
    // The user nobody has to pass the link's directory, which mkdtemp made for its owner alone.
    fs::permissions(fs::path(sim.link()).parent_path(), fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add);
    fs::permissions(copy_dir.path(), fs::perms::owner_all | fs::perms::group_exec | fs::perms::others_exec);
    fs::copy_file(UGVWATCH_CLI_PATH, copy_dir / "ugvwatch", fs::copy_options::overwrite_existing);
    argv[0] = (copy_dir / "ugvwatch").string();
    argv.insert(argv.begin(), {"/usr/bin/setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", "--"});
  }
  testing::ChildProcess dump(argv);
  const int status = dump.finish(10s);
  ::close(held);
  INFO(dump.err());
  CHECK(status == 1);
  CHECK(dump.err().find("serial device " + sim.link()) != std::string::npos);
  CHECK(dump.err().find("is busy: another process holds it open") != std::string::npos);
}

TEST_CASE("ugvwatchd on a pty (1024 steps, 7.5 Hz): detections at the sensor's rate, laser ok, and again after "
          "an unplug",
          "[daemon][process][serial][fault]") {
  // Unplugged after 25 scans (about 3.3 s), back a second later on a new pty.
  testing::PtySimProcess sim({"--pp", pp_flag(450), "--disconnect-after", "25", "--replug-ms", "1000"});
  testing::UdpCollector alarms;
  testing::ChildProcess daemon({UGVWATCH_DAEMON_PATH, "--config", kShippedConfig, "--set",
                                "laser.address=\"" + sim.address() + "\"", "--set",
                                "alarm.destinations=[\"127.0.0.1:" + std::to_string(alarms.port()) + "\"]", "--set",
                                "alarm.send_empty=true", "--set", "alarm.heartbeat_hz=5.0", "--set",
                                "laser.reconnect_backoff_min_ms=20", "--set",
                                "laser.reconnect_backoff_max_ms=200", "--set", "camera.backend=\"none\""});
  REQUIRE(daemon.started());
  const auto first = alarms.collect(3000ms);
  // 7.5 Hz for about 3 s, less the start.
  CHECK(only<output::DetectionMessage>(first).size() >= 12);
  auto heartbeats = only<output::HeartbeatMessage>(first);
  REQUIRE_FALSE(heartbeats.empty());
  CHECK(heartbeats.back().laser == SensorState::ok);

  // Through the unplug (at about 3.3 s of streaming) and the replug a second later: a heartbeat
  // says down, a later one ok again, and detections go on at the sensor's rate around the gap.
  const auto second = alarms.collect(4500ms);
  heartbeats = only<output::HeartbeatMessage>(second);
  const auto down = std::find_if(heartbeats.begin(), heartbeats.end(),
                                 [](const output::HeartbeatMessage& h) { return h.laser == SensorState::down; });
  REQUIRE(down != heartbeats.end());
  CHECK(std::any_of(down, heartbeats.end(),
                    [](const output::HeartbeatMessage& h) { return h.laser == SensorState::ok; }));
  // 4.5 s at 7.5 Hz less about 1.3 s away.
  CHECK(only<output::DetectionMessage>(second).size() >= 15);
  ::kill(daemon.pid(), SIGTERM);
  CHECK(daemon.finish(5s) == 0);
  INFO(daemon.err());
  CHECK(daemon.err().find("streaming steps 128..895 of the ") != std::string::npos);
  CHECK(daemon.err().find("serial device hung up") != std::string::npos);
}
