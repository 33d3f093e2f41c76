// What the processes write to stderr when their inputs are hostile (docs/reliability.md, "Logs"):
// the real ugvwatchd and `ugvwatch scip-dump`, each against the real simulated sensor
// (`ugvwatch sim`) sending garbage and its other faults. Every byte of their stderr is checked:
// no control byte other than newline and tab, nothing that is not well-formed UTF-8. And a
// failing alarm destination is reported, but not once per datagram.
#include <catch2/catch.hpp>

#include <csignal>
#include <string>
#include <vector>

#include "daemon_rig.hpp"
#include "support/child_process.hpp"
#include "support/log_text_checks.hpp"
#include "support/sim_process.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

using testing::SimProcess;

std::vector<std::string> daemon_argv(const std::string& laser, std::uint16_t alarm_port) {
  return {UGVWATCH_DAEMON_PATH,
          "--log-level", "info",
          "--set", "laser.address=\"" + laser + "\"",
          "--set", "camera.backend=\"none\"",
          "--set", "alarm.destinations=[\"127.0.0.1:" + std::to_string(alarm_port) + "\"]",
          "--set", "laser_model.path=\"" + testing::simulator_laser_model() + "\"",
          "--set", std::string("laser_model.threshold=") + testing::kSimulatorModelThreshold,
          "--set", "laser.reconnect_backoff_min_ms=20"};
}

// Where `text` breaks the rule, shown with what surrounds it, for the failure message.
std::string describe_unfit(const std::string& text) {
  const auto at = testing::first_unfit_byte(text);
  if (!at) return "";
  const auto from = *at >= 60 ? *at - 60 : 0;
  std::string shown;
  for (std::size_t i = from; i < std::min(text.size(), *at + 20); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      shown.push_back(static_cast<char>(c));
    } else {
      constexpr char digits[] = "0123456789abcdef";
      shown += std::string("<") + digits[c >> 4] + digits[c & 15] + ">";
    }
  }
  return "byte " + std::to_string(*at) + " of " + std::to_string(text.size()) + ": ..." + shown + "...";
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + what.size())) ++n;
  return n;
}

}  // namespace

TEST_CASE("logs: garbage from the sensor never reaches stderr raw, in ugvwatchd or in scip-dump",
          "[daemon][process][logs][fault]") {
  // Each set of the simulator's faults, with garbage in all of them (random bytes 0..255 before
  // scan replies, newlines included, so that garbage also lands inside echoes and status lines).
  const std::vector<std::vector<std::string>> fault_sets = {
      {"--garbage-every", "1"},
      {"--garbage-every", "3", "--bad-checksum-every", "4", "--truncate-every", "5", "--split-writes"},
      {"--garbage-every", "2", "--disconnect-after", "40", "--no-time-sync"},
      {"--garbage-every", "2", "--reboot-after", "50", "--seed", "7"},
  };
  testing::UdpCollector alarms;
  for (const auto& faults : fault_sets) {
    std::string flags;
    for (const auto& f : faults) flags += f + " ";
    INFO("ugvwatch sim " << flags);
    SimProcess sim_for_daemon(faults);
    SimProcess sim_for_dump(faults);
    testing::ChildProcess daemon(daemon_argv(sim_for_daemon.address(), alarms.port()));
    testing::ChildProcess dump({UGVWATCH_CLI_PATH, "--log-level", "info", "scip-dump", "--laser", sim_for_dump.address()});
    REQUIRE(daemon.started());
    REQUIRE(dump.started());
    // Both read meanwhile: scip-dump prints 40 scans a second, which must not fill its pipe. For
    // 1.5 s at least, and on until a few good scans came through (a loaded or sanitized machine
    // takes longer for them), at most 15 s.
    const bool some_good = faults[1] != "1";  // with garbage before every reply there are none
    const auto deadline = std::chrono::steady_clock::now() + 15s;
    for (int i = 0; (i < 30 || (some_good && count_of(dump.out(), "\"ranges_mm\"") <= 10)) &&
                    std::chrono::steady_clock::now() < deadline;
         ++i) {
      daemon.read_for(50ms);
      dump.read_for(50ms);
    }
    ::kill(daemon.pid(), SIGTERM);
    ::kill(dump.pid(), SIGTERM);
    CHECK(daemon.finish(10s) == 0);
    CHECK(dump.finish(10s) == 0);

    // The processes did see the faults and said so: the check below is not of a silent run.
    CHECK(daemon.err().find("warning laser 127.0.0.1:") != std::string::npos);
    CHECK(dump.err().find("warning laser 127.0.0.1:") != std::string::npos);
    // And the good scans still came through (with garbage before every reply there are none).
    if (some_good) CHECK(count_of(dump.out(), "\"ranges_mm\"") > 10);

    INFO("ugvwatchd stderr: " << describe_unfit(daemon.err()));
    CHECK_FALSE(testing::first_unfit_byte(daemon.err()).has_value());
    INFO("scip-dump stderr: " << describe_unfit(dump.err()));
    CHECK_FALSE(testing::first_unfit_byte(dump.err()).has_value());
  }
}

TEST_CASE("logs: a failing alarm destination is logged at once, then not once per datagram",
          "[daemon][process][logs][fault]") {
  // A loopback port that is closed: bound, then released, so nobody listens on it.
  std::uint16_t closed_port = 0;
  {
    testing::UdpCollector taken;
    closed_port = taken.port();
  }
  SimProcess sim;
  auto argv = daemon_argv(sim.address(), closed_port);
  argv.insert(argv.end(), {"--set", "alarm.send_empty=true"});  // a datagram every cycle, 40 a second
  testing::ChildProcess daemon(argv);
  REQUIRE(daemon.started());
  const std::string line = "alarm destination 127.0.0.1:" + std::to_string(closed_port) + ": datagram not delivered";
  CHECK(daemon.wait_for_stderr(line, 10s));  // reported as soon as it fails
  daemon.read_for(3s);                      // ~120 more datagrams refused meanwhile
  ::kill(daemon.pid(), SIGTERM);
  CHECK(daemon.finish(10s) == 0);
  INFO(daemon.err());
  // One line, not one per refused datagram: the next is due a whole interval after the first.
  CHECK(count_of(daemon.err(), line) == 1);
  CHECK_FALSE(testing::first_unfit_byte(daemon.err()).has_value());
}
