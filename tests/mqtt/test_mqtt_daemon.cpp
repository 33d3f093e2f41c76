// ugvwatchd's fleet output through a real broker (docs/mqtt.md): Debian's mosquitto on a loopback
// port of the test's own, the daemon as a process on the simulated sensor, a subscriber of the
// test's own. What a control station relies on: every detection delivered at QoS 1, the UDP
// alarms untouched by the broker's fate, the stream back after a broker restart, "offline" when
// the daemon dies, and a refused login said clearly instead of a crash.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include "../daemon/daemon_rig.hpp"
#include "mqtt_collector.hpp"
#include "support/child_process.hpp"
#include "support/config_file.hpp"
#include "support/mosquitto_broker.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

std::string daemon_config_text(std::uint16_t laser_port, std::uint16_t alarm_port, const std::string& mqtt_url,
                               const std::string& extra_mqtt = "") {
  return "[node]\nname = \"ugv7\"\n[laser]\naddress = \"tcp://127.0.0.1:" + std::to_string(laser_port) +
         "\"\nreconnect_backoff_min_ms = 20\n[camera]\nbackend = \"none\"\n[alarm]\ndestinations = [\"127.0.0.1:" +
         std::to_string(alarm_port) + "\"]\nsend_empty = true\nheartbeat_hz = 4.0\n[laser_model]\npath = \"" +
         testing::simulator_laser_model() + "\"\nthreshold = " + testing::kSimulatorModelThreshold +
         "\n[mqtt]\nurl = \"" + mqtt_url +
         "\"\nkeepalive_s = 5\nreconnect_backoff_min_ms = 50\nreconnect_backoff_max_ms = 400\n" + extra_mqtt;
}

std::vector<output::DetectionMessage> udp_detections(const std::vector<output::AlarmMessage>& messages) {
  std::vector<output::DetectionMessage> out;
  for (const auto& m : messages)
    if (const auto* d = std::get_if<output::DetectionMessage>(&m)) out.push_back(*d);
  return out;
}

std::size_t count_on(const std::vector<testing::CollectedMessage>& messages, std::string_view suffix) {
  return static_cast<std::size_t>(std::count_if(messages.begin(), messages.end(),
                                                [&](const auto& m) { return m.topic.ends_with(suffix); }));
}

bool running(pid_t pid) { return ::waitpid(pid, nullptr, WNOHANG) == 0; }

// A daemon on the simulated sensor, alarms to a UDP collector, MQTT to `mqtt_url`.
struct DaemonUnderTest {
  testing::UdpCollector alarms;
  sim::SimulatedSensor sensor{{}, std::make_unique<sim::SceneScanSource>(sim::ScenarioKind::gym_static, 2)};
  std::unique_ptr<testing::ConfigFile> file;
  std::unique_ptr<testing::ChildProcess> process;

  explicit DaemonUnderTest(const std::string& mqtt_url, const std::string& extra_mqtt = "") {
    sensor.start();
    file = std::make_unique<testing::ConfigFile>(
        daemon_config_text(sensor.port(), alarms.port(), mqtt_url, extra_mqtt));
    process = std::make_unique<testing::ChildProcess>(
        std::vector<std::string>{UGVWATCH_DAEMON_PATH, "--config", file->path.string()});
    if (!process->started()) throw std::runtime_error("ugvwatchd did not start");
  }
  // UDP datagrams until one passes `pred` or `timeout` (all of them are returned).
  template <typename Pred>
  std::vector<output::AlarmMessage> udp_until(Pred pred, std::chrono::milliseconds timeout) {
    std::vector<output::AlarmMessage> all;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      for (auto& m : alarms.collect(100ms)) {
        const bool done = pred(m);
        all.push_back(std::move(m));
        if (done) return all;
      }
    }
    return all;
  }
};

bool heartbeat_with_mqtt(const output::AlarmMessage& m, SensorState state) {
  const auto* h = std::get_if<output::HeartbeatMessage>(&m);
  return h != nullptr && h->mqtt == state;
}

}  // namespace

TEST_CASE("mqtt: every detection seq reaches a QoS 1 subscriber, the same documents as the datagrams",
          "[mqtt][broker][process]") {
  testing::MosquittoBroker broker;
  testing::MqttCollector subscriber(broker.port(), "ugv7");
  REQUIRE(subscriber.wait_subscribed(10s));

  DaemonUnderTest d(broker.url());
  // From the first detection over the broker on, three seconds of the daemon's output.
  REQUIRE(subscriber.wait_for([](const auto& m) { return count_on(m, "/detection") > 0; }, 30s));
  const auto udp = d.alarms.collect(3000ms);
  REQUIRE(subscriber.wait_for([](const auto& m) { return count_on(m, "/heartbeat") >= 4; }, 10s));

  // A clean stop: the last detections are sent, then "offline" (not the will: a DISCONNECT).
  ::kill(d.process->pid(), SIGTERM);
  CHECK(d.process->finish(5s) == 0);
  REQUIRE(subscriber.wait_for(
      [](const auto& m) {
        const auto s = testing::statuses(m);
        return !s.empty() && s.back() == "offline";
      },
      5s));
  const auto messages = subscriber.messages();
  for (const auto& m : messages) CHECK(m.invalid == "");

  // Detections: 0, 1, 2, ... with none missing (a QoS 1 duplicate may come twice).
  const auto seqs = testing::seqs_on(messages, "/detection");
  const std::set<std::uint64_t> distinct(seqs.begin(), seqs.end());
  REQUIRE(distinct.size() > 60);  // more than 1.5 s of 40 Hz scans
  CHECK(*distinct.begin() == 0);
  CHECK(*distinct.rbegin() == distinct.size() - 1);
  CHECK(std::is_sorted(seqs.begin(), seqs.end()));

  // Heartbeats number their own topic, and say the broker is there.
  const auto heartbeat_seqs = testing::seqs_on(messages, "/heartbeat");
  const std::set<std::uint64_t> heartbeats(heartbeat_seqs.begin(), heartbeat_seqs.end());
  CHECK(*heartbeats.begin() == 0);
  CHECK(*heartbeats.rbegin() == heartbeats.size() - 1);
  bool heartbeat_ok = false;
  for (const auto& m : messages)
    if (const auto* h = m.parsed ? std::get_if<output::HeartbeatMessage>(&*m.parsed) : nullptr)
      heartbeat_ok = heartbeat_ok || (h->mqtt == SensorState::ok && h->mqtt_dropped == 0u);
  CHECK(heartbeat_ok);
  CHECK(testing::statuses(messages).front() == "online");

  // The same documents as the datagrams: every UDP detection of the window is on the broker,
  // with the same scan, humans and send time (seq is the topic's own).
  std::map<std::int64_t, output::DetectionMessage> by_stamp;
  for (const auto& m : messages)
    if (const auto* det = m.parsed ? std::get_if<output::DetectionMessage>(&*m.parsed) : nullptr)
      by_stamp.emplace(det->stamp_ns, *det);
  const auto udp_dets = udp_detections(udp);
  REQUIRE(udp_dets.size() > 60);
  for (const auto& u : udp_dets) {
    const auto found = by_stamp.find(u.stamp_ns);
    REQUIRE(found != by_stamp.end());
    auto expected = u;
    expected.seq = found->second.seq;
    CHECK(found->second == expected);
  }
}

TEST_CASE("mqtt: a killed broker leaves detection and UDP alarms going, and its restart brings the stream back",
          "[mqtt][broker][process]") {
  testing::MosquittoBroker broker;
  auto subscriber = std::make_unique<testing::MqttCollector>(broker.port(), "+");
  REQUIRE(subscriber->wait_subscribed(10s));
  DaemonUnderTest d(broker.url());
  REQUIRE(subscriber->wait_for([](const auto& m) { return count_on(m, "/detection") > 10; }, 30s));
  const auto before = testing::seqs_on(subscriber->messages(), "/detection");

  broker.kill();
  // The daemon says so in its heartbeat (over UDP) and log, once, and goes on detecting.
  const auto down = d.udp_until([](const auto& m) { return heartbeat_with_mqtt(m, SensorState::down); }, 10s);
  REQUIRE((!down.empty() && heartbeat_with_mqtt(down.back(), SensorState::down)));
  const auto& hb = std::get<output::HeartbeatMessage>(down.back());
  REQUIRE(hb.mqtt_reason.has_value());
  CHECK(hb.mqtt_reason->find(broker.url()) != std::string::npos);
  const auto during = d.alarms.collect(1500ms);
  CHECK(udp_detections(during).size() > 40);  // 40 Hz scans, send_empty
  CHECK(running(d.process->pid()));

  broker.start();
  subscriber = std::make_unique<testing::MqttCollector>(broker.port(), "+");
  REQUIRE(subscriber->wait_subscribed(10s));
  REQUIRE(subscriber->wait_for([](const auto& m) { return count_on(m, "/detection") > 20; }, 20s));
  const auto after_messages = subscriber->messages();
  const auto after = testing::seqs_on(after_messages, "/detection");
  // The same process's numbering, on from where it was: no daemon restart. The first seqs may be
  // detections sent again after the reconnect (unacknowledged when the broker died: among the 20
  // newest, which may be in flight), so it is the newest that must be past what came before.
  CHECK(*std::max_element(after.begin(), after.end()) > before.back());
  CHECK(after.front() + 20 >= before.back());
  // In order, but for the detections unacknowledged when the broker died: libmosquitto sends
  // those again after the reconnect, and they may come after newer ones (at most the 20 that
  // may be in flight; a subscriber sees them as late, not lost).
  std::size_t late = 0;
  for (std::size_t i = 1, highest = after[0]; i < after.size(); highest = std::max<std::size_t>(highest, after[i]), ++i)
    late += after[i] < highest ? 1 : 0;
  CHECK(late <= 20);
  // A restarted broker without persistence knows "online" again: it was published on reconnect.
  const auto s = testing::statuses(after_messages);
  REQUIRE(!s.empty());
  CHECK(s.front() == "online");
  const auto ok = d.udp_until([](const auto& m) { return heartbeat_with_mqtt(m, SensorState::ok); }, 5s);
  CHECK((!ok.empty() && heartbeat_with_mqtt(ok.back(), SensorState::ok)));
  d.process->read_for(100ms);
  // One line per change of state, not one per attempt (about ten of them) or per message.
  const auto& log = d.process->err();
  const auto lines_with = [&](std::string_view text) {
    std::size_t n = 0;
    for (auto at = log.find(text); at != std::string::npos; at = log.find(text, at + 1)) ++n;
    return n;
  };
  const auto down_lines = lines_with("mqtt: cannot connect") + lines_with("mqtt: connection to");
  CHECK(down_lines >= 1);
  CHECK(down_lines <= 2);
  CHECK(lines_with("mqtt: connected to") == 2);
}

TEST_CASE("mqtt: a killed daemon makes the broker publish its last will, offline", "[mqtt][broker][process]") {
  testing::MosquittoBroker broker;
  testing::MqttCollector subscriber(broker.port(), "ugv7");
  REQUIRE(subscriber.wait_subscribed(10s));
  DaemonUnderTest d(broker.url());
  REQUIRE(subscriber.wait_for(
      [](const auto& m) {
        const auto s = testing::statuses(m);
        return !s.empty() && s.back() == "online";
      },
      30s));
  ::kill(d.process->pid(), SIGKILL);
  d.process->finish(5s);
  CHECK(subscriber.wait_for(
      [](const auto& m) {
        const auto s = testing::statuses(m);
        return !s.empty() && s.back() == "offline";
      },
      5s));
  // Retained: a control station that subscribes later learns it too.
  testing::MqttCollector late(broker.port(), "ugv7");
  REQUIRE(late.wait_subscribed(10s));
  REQUIRE(late.wait_for([](const auto& m) { return !testing::statuses(m).empty(); }, 5s));
  const auto retained = late.messages();
  CHECK(testing::statuses(retained).front() == "offline");
}

TEST_CASE("mqtt: a wrong password is a clear error in log and heartbeat, and the daemon goes on",
          "[mqtt][broker][process]") {
  testing::MosquittoBroker broker(testing::BrokerUser{"ugv7", "right horse battery"});
  const auto password = broker.dir() / "client-password";
  std::ofstream(password) << "wrong staple\n";
  DaemonUnderTest d(broker.url(), "username = \"ugv7\"\npassword_file = \"" + password.string() + "\"\n");

  const auto down = d.udp_until(
      [](const auto& m) {
        const auto* h = std::get_if<output::HeartbeatMessage>(&m);
        return h != nullptr && h->mqtt_reason && h->mqtt_reason->find("refused") != std::string::npos;
      },
      20s);
  REQUIRE(!down.empty());
  const auto& hb = std::get<output::HeartbeatMessage>(down.back());
  CHECK(hb.mqtt == SensorState::down);
  REQUIRE(hb.mqtt_reason.has_value());
  CHECK(hb.mqtt_reason->find("mqtt.password_file") != std::string::npos);
  REQUIRE(d.process->wait_for_stderr("refused the connection", 5s));
  CHECK(d.process->err().find("mqtt.username and mqtt.password_file") != std::string::npos);
  // Still detecting, alarms still going; many refused attempts, one line.
  const auto later = d.alarms.collect(1500ms);
  CHECK(udp_detections(later).size() > 40);
  CHECK(running(d.process->pid()));
  const auto& log = d.process->err();
  std::size_t refusals = 0;
  for (std::size_t at = log.find("refused the connection"); at != std::string::npos;
       at = log.find("refused the connection", at + 1))
    ++refusals;
  CHECK(refusals == 1);
  ::kill(d.process->pid(), SIGTERM);
  CHECK(d.process->finish(5s) == 0);
}

TEST_CASE("mqtt: SIGHUP with new [mqtt] settings restarts the MQTT client alone", "[mqtt][broker][process]") {
  testing::MosquittoBroker broker;
  testing::MqttCollector subscriber(broker.port(), "ugv7");
  REQUIRE(subscriber.wait_subscribed(10s));
  // First towards a port where no broker is.
  DaemonUnderTest d("mqtt://127.0.0.1:" + std::to_string(testing::free_loopback_port()));
  REQUIRE(d.udp_until([](const auto& m) { return heartbeat_with_mqtt(m, SensorState::down); }, 20s).size() > 0);
  d.file->write(daemon_config_text(d.sensor.port(), d.alarms.port(), broker.url()));
  ::kill(d.process->pid(), SIGHUP);
  REQUIRE(subscriber.wait_for([](const auto& m) { return count_on(m, "/detection") > 10; }, 20s));
  REQUIRE(d.process->wait_for_stderr("reload: mqtt.url", 5s));
  // The UDP stream went on through the reload: one process, one numbering.
  const auto udp = d.alarms.collect(500ms);
  CHECK(udp_detections(udp).size() > 5);
  CHECK(running(d.process->pid()));
}

TEST_CASE("ugvwatch listen --mqtt prints a node's documents from the broker", "[mqtt][broker][process][cli]") {
  testing::MosquittoBroker broker;
  DaemonUnderTest d(broker.url());
  testing::ChildProcess listen(
      {UGVWATCH_CLI_PATH, "listen", "--mqtt", broker.url(), "--node", "ugv7", "--count", "30"});
  REQUIRE(listen.started());
  CHECK(listen.finish(60s) == 0);
  const auto& out = listen.out();
  CHECK(std::count(out.begin(), out.end(), '\n') == 30);
  CHECK(out.find("ugv7 #") != std::string::npos);
  CHECK(out.find(" detection ") != std::string::npos);
  CHECK(listen.err().find("connected to " + broker.url()) != std::string::npos);
  CHECK(listen.err().find("lost") == std::string::npos);

  testing::ChildProcess bad({UGVWATCH_CLI_PATH, "listen", "--mqtt", "http://127.0.0.1:1883"});
  CHECK(bad.finish(10s) == 2);
  CHECK(bad.err().find("--mqtt") != std::string::npos);
}
