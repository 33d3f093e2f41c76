// ugvwatchd as a process, as systemd runs it: exit codes, --check-config, SIGTERM, SIGHUP.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <set>
#include <sstream>

#include "daemon_rig.hpp"
#include "support/child_process.hpp"
#include "support/config_file.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/output/udp_sender.hpp"
#include "ugvwatch/sim/recording_synthesizer.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

using testing::ConfigFile;

std::string config_text(std::uint16_t laser_port, std::uint16_t alarm_port, const std::string& rule) {
  return "[laser]\naddress = \"tcp://127.0.0.1:" + std::to_string(laser_port) +
         "\"\n[camera]\nbackend = \"none\"\n[fusion]\nrule = \"" + rule + "\"\n[alarm]\ndestinations = [\"127.0.0.1:" +
         std::to_string(alarm_port) + "\"]\nsend_empty = true\n[laser_model]\npath = \"" +
         testing::simulator_laser_model() + "\"\nthreshold = " + testing::kSimulatorModelThreshold + "\n";
}

std::size_t count_with_rule(const std::vector<output::AlarmMessage>& messages, const std::string& rule) {
  std::size_t n = 0;
  for (const auto& m : messages) {
    if (const auto* d = std::get_if<output::DetectionMessage>(&m); d && d->fusion == rule) ++n;
  }
  return n;
}

}  // namespace

TEST_CASE("ugvwatchd: --check-config accepts a valid file and names key and line of a bad one", "[daemon][process]") {
  ConfigFile good(config_text(10940, 5600, "mean"));
  testing::ChildProcess ok({UGVWATCH_DAEMON_PATH, "--config", good.path.string(), "--check-config"});
  CHECK(ok.finish(10s) == 0);

  ConfigFile bad("[node]\nname = \"ugv1\"\n[fusion]\nrule = \"maxx\"\n");
  testing::ChildProcess rejected({UGVWATCH_DAEMON_PATH, "--config", bad.path.string(), "--check-config"});
  CHECK(rejected.finish(10s) == 2);
  CHECK(rejected.err().find(bad.path.filename().string() + ":4: fusion.rule") != std::string::npos);

  testing::ChildProcess bad_set({UGVWATCH_DAEMON_PATH, "--set", "alarm.send_empty=maybe", "--check-config"});
  CHECK(bad_set.finish(10s) == 2);
  CHECK(bad_set.err().find("alarm.send_empty") != std::string::npos);

  testing::ChildProcess bad_arg({UGVWATCH_DAEMON_PATH, "--no-such-option"});
  CHECK(bad_arg.finish(10s) == 2);
  CHECK(std::count(bad_arg.err().begin(), bad_arg.err().end(), '\n') == 1);
}

TEST_CASE("ugvwatchd: SIGHUP reloads a good config, keeps running on a bad one, SIGTERM stops in 2 s",
          "[daemon][process]") {
  testing::UdpCollector alarms;
  sim::SimulatedSensor sensor({}, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_static, 2));
  sensor.start();
  ConfigFile file(config_text(sensor.port(), alarms.port(), "mean"));
  testing::ChildProcess daemon({UGVWATCH_DAEMON_PATH, "--config", file.path.string()});
  REQUIRE(daemon.started());

  // From its first detection on (its start-up, much longer under a sanitizer, is not the subject).
  for (int i = 0; i < 150; ++i) {
    if (count_with_rule(alarms.collect(100ms), "mean") > 0) break;
  }
  const auto before = alarms.collect(1500ms);
  CHECK(count_with_rule(before, "mean") > 20);

  // A broken file: rejected, the daemon goes on with what it had.
  file.write("[fusion]\nrule = \"maxx\"\n");
  ::kill(daemon.pid(), SIGHUP);
  REQUIRE(daemon.wait_for_stderr("reload rejected", 5s));
  const auto after_bad = alarms.collect(1000ms);
  CHECK(count_with_rule(after_bad, "mean") > 20);
  CHECK(count_with_rule(after_bad, "max") == 0);

  // A good change: applied.
  file.write(config_text(sensor.port(), alarms.port(), "max"));
  ::kill(daemon.pid(), SIGHUP);
  alarms.collect(800ms);  // datagrams sent before the reload was read
  const auto after_good = alarms.collect(1000ms);
  CHECK(count_with_rule(after_good, "max") > 20);
  CHECK(count_with_rule(after_good, "mean") == 0);

  const auto t0 = std::chrono::steady_clock::now();
  ::kill(daemon.pid(), SIGTERM);
  CHECK(daemon.finish(5s) == 0);
  CHECK(std::chrono::steady_clock::now() - t0 < 2s);
}

namespace {

// Socket inodes of a process's open descriptors.
std::set<std::string> socket_inodes(pid_t pid) {
  std::set<std::string> inodes;
  for (const auto& entry : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd")) {
    std::error_code ec;
    const auto target = fs::read_symlink(entry.path(), ec).string();
    if (!ec && target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  return inodes;
}

// TCP sockets in LISTEN state (st 0A) among `inodes`, from the kernel's tables.
std::size_t listening_tcp(const std::set<std::string>& inodes) {
  std::size_t n = 0;
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string sl, local, remote, state, queues, timer, retransmits, uid, timeout, inode;
      fields >> sl >> local >> remote >> state >> queues >> timer >> retransmits >> uid >> timeout >> inode;
      if (state == "0A" && inodes.count(inode) != 0) ++n;
    }
  }
  return n;
}

}  // namespace

TEST_CASE("ugvwatchd: listens on nothing, and datagrams sent to its socket change nothing", "[daemon][process][fault]") {
  output::ReceiverOptions options;
  options.bind = output::parse_bind_address("127.0.0.1:0").value();
  auto receiver = output::DatagramReceiver::open(options).value();
  const auto alarm_port = receiver->local_address().port();
  sim::SimulatedSensor sensor({}, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_static, 2));
  sensor.start();
  auto text = config_text(sensor.port(), alarm_port, "mean");
  text.replace(text.find("send_empty = true\n"), 18, "send_empty = true\nheartbeat_hz = 5.0\n");
  ConfigFile file(text);
  testing::ChildProcess daemon({UGVWATCH_DAEMON_PATH, "--config", file.path.string()});
  REQUIRE(daemon.started());

  // Everything it receives it parses; remembers where the daemon sends from.
  std::optional<output::SocketAddress> daemon_socket;
  const auto collect = [&](std::chrono::milliseconds duration) {
    std::vector<output::AlarmMessage> messages;
    const auto until = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < until) {
      auto got = receiver->receive(50ms);
      if (!got || !got.value()) continue;
      daemon_socket = got.value()->source;
      auto parsed = output::parse_datagram(got.value()->bytes);
      REQUIRE(parsed);
      messages.push_back(std::move(parsed).value());
    }
    return messages;
  };
  // From its first detection on (its start-up, much longer under a sanitizer, is not the subject).
  for (int i = 0; i < 150; ++i) {
    if (count_with_rule(collect(100ms), "mean") > 0) break;
  }
  const auto before = collect(1500ms);
  REQUIRE(daemon_socket);
  REQUIRE(count_with_rule(before, "mean") > 20);
  CHECK(listening_tcp(socket_inodes(daemon.pid())) == 0);

  // Garbage, valid-looking alarm datagrams and a config-like text, from another socket, at the
  // daemon's own sending socket; and a TCP connection attempt to the same port.
  {
    output::UdpSenderOptions intruder_options;
    intruder_options.destinations.push_back(
        config::UdpDestination{{"127.0.0.1", daemon_socket->port(), config::HostKind::ipv4}, config::Delivery::unicast});
    auto intruder = output::UdpSender::open(intruder_options);
    REQUIRE(intruder);
    const std::vector<std::string> junk = {
        std::string(1200, '\xff'), "{\"v\":1,\"type\":\"heartbeat\",\"node\":\"ugv1\",\"seq\":0}",
        "[fusion]\nrule = \"max\"\n", "STOP", std::string("\0\0\0\0", 4)};
    for (int i = 0; i < 400; ++i) intruder.value()->send(junk[static_cast<std::size_t>(i) % junk.size()]);
    const int tcp = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(daemon_socket->port());
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    CHECK(::connect(tcp, reinterpret_cast<const sockaddr*>(&to), sizeof to) != 0);  // refused: nothing listens
    ::close(tcp);
  }
  const auto after = collect(1500ms);

  // The same daemon (no restart: seq and uptime go on), the same configuration, the same rate.
  REQUIRE_FALSE(after.empty());
  const auto last_seq = [](const std::vector<output::AlarmMessage>& ms) {
    return std::visit([](const auto& m) { return m.seq; }, ms.back());
  };
  const auto first_after = std::visit([](const auto& m) { return m.seq; }, after.front());
  CHECK(first_after > last_seq(before));
  CHECK(last_seq(after) - first_after + 1 == after.size());  // nothing lost or repeated
  CHECK(count_with_rule(after, "mean") > 20);
  CHECK(count_with_rule(after, "max") == 0);
  double uptime_before = 0;
  for (const auto& m : before) {
    if (const auto* hb = std::get_if<output::HeartbeatMessage>(&m)) uptime_before = hb->uptime_s.value_or(0);
  }
  std::size_t heartbeats_after = 0;
  for (const auto& m : after) {
    if (const auto* hb = std::get_if<output::HeartbeatMessage>(&m)) {
      ++heartbeats_after;
      CHECK(hb->laser == SensorState::ok);
      CHECK(hb->uptime_s.value_or(0) > uptime_before);
    }
  }
  CHECK(heartbeats_after >= 5);
  ::kill(daemon.pid(), SIGTERM);
  CHECK(daemon.finish(5s) == 0);
}

TEST_CASE("ugvwatchd: SIGTERM in the middle of a full-speed replay with the vision stage busy stops in 2 s",
          "[daemon][process][fault]") {
  const testing::TempDir tmp;
  const auto dir = tmp / "recording";
  sim::SynthesisOptions synthesis;
  synthesis.scene = sim::ScenarioKind::gym_moving;
  synthesis.seconds = 20;
  synthesis.camera_fps = 30;
  synthesis.render_frame = testing::textured_frame;
  REQUIRE(sim::synthesize_recording(dir, synthesis));
  testing::ChildProcess daemon({UGVWATCH_DAEMON_PATH, "--replay", dir.string(), "--replay-speed", "0",
                                "--replay-passes", "1000", "--set", "camera.backend=\"aravis\"", "--set",
                                "camera.fps=30.0", "--set", "alarm.destinations=[\"127.0.0.1:9\"]", "--set",
                                "laser_model.path=\"" + testing::simulator_laser_model() + "\"", "--set",
                                std::string("laser_model.threshold=") + testing::kSimulatorModelThreshold});
  REQUIRE(daemon.started());
  REQUIRE(daemon.wait_for_stderr("running", 10s));
  std::this_thread::sleep_for(1500ms);
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(daemon.pid(), SIGTERM);
  CHECK(daemon.finish(10s) == 0);
  CHECK(std::chrono::steady_clock::now() - t0 < 2s);
  CHECK(daemon.err().find("stopped") != std::string::npos);
}
