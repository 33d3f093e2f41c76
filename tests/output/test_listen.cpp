// `ugvwatch listen` end to end: the built program on a loopback port, fed by a plain socket.
#include <catch2/catch.hpp>
#include <cstdio>
#include <ctime>
#include <sstream>

#include "output/loopback_socket.hpp"
#include "output/message_fixtures.hpp"
#include "support/child_process.hpp"
#include "ugvwatch/output/datagram_encoder.hpp"

using namespace ugvwatch;
using namespace ugvwatch::output;
using namespace std::chrono_literals;
using output::testing::LoopbackSocket;
using ugvwatch::testing::ChildProcess;

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The scan time as the listener should print it: local time, to the millisecond.
std::string expected_clock(std::int64_t ns) {
  const std::time_t seconds = ns / 1'000'000'000;
  std::tm local{};
  localtime_r(&seconds, &local);
  char text[16];
  std::strftime(text, sizeof(text), "%H:%M:%S", &local);
  char millis[8];
  std::snprintf(millis, sizeof(millis), ".%03d", static_cast<int>((ns / 1'000'000) % 1000));
  return std::string(text) + millis;
}

std::string encoded(const AlarmMessage& message) {
  DatagramEncoder encoder;
  const auto text = std::visit([&](const auto& m) { return encoder.encode(m); }, message);
  REQUIRE(text.ok());
  return std::string(*text);
}

}  // namespace

TEST_CASE("output: listen --json prints the valid datagrams and reports the rest", "[output][listen]") {
  const auto port = output::testing::closed_port("127.0.0.1");
  ChildProcess listen(
      {UGVWATCH_CLI_PATH, "listen", "--bind", "127.0.0.1:" + std::to_string(port), "--count", "3", "--json"});
  REQUIRE(listen.started());
  REQUIRE(listen.wait_for_stderr("listening on 127.0.0.1:" + std::to_string(port), 10s));

  auto detection = output::testing::contract_detection();
  auto heartbeat = output::testing::contract_heartbeat();
  detection.seq = 10;
  heartbeat.seq = 11;
  auto later = detection;
  later.seq = 13;  // #12 never sent: one datagram lost
  const std::vector<std::string> valid{encoded(detection), encoded(heartbeat), encoded(later)};
  auto invalid = valid[0];
  invalid.replace(invalid.find(R"("p":0.870)"), 9, R"("p":"high")");

  LoopbackSocket client("127.0.0.1");
  REQUIRE(client.ok());
  REQUIRE(client.send_to("127.0.0.1", port, valid[0]));
  REQUIRE(client.send_to("127.0.0.1", port, invalid));
  REQUIRE(client.send_to("127.0.0.1", port, valid[1]));
  REQUIRE(client.send_to("127.0.0.1", port, valid[2]));

  REQUIRE(listen.finish(10s) == 0);
  CHECK(lines_of(listen.out()) == valid);
  const auto client_address = "127.0.0.1:" + std::to_string(client.port());
  CHECK(listen.err().find("invalid datagram from " + client_address + ": humans[0].p: not a number\n") !=
        std::string::npos);
  CHECK(listen.err().find("ugv1 (" + client_address + "): 1 datagram lost between #11 and #13\n") !=
        std::string::npos);
  CHECK(listen.err().find("3 datagrams printed, 1 invalid") != std::string::npos);
}

TEST_CASE("output: listen prints one readable line per datagram", "[output][listen]") {
  const auto port = output::testing::closed_port("::1");
  if (port == 0) {
    WARN("no IPv6 loopback here; skipped");
    return;
  }
  ChildProcess listen(
      {UGVWATCH_CLI_PATH, "listen", "--bind", "[::1]:" + std::to_string(port), "--count", "3"});
  REQUIRE(listen.started());
  REQUIRE(listen.wait_for_stderr("listening on [::1]:" + std::to_string(port), 10s));

  auto detection = output::testing::contract_detection();
  detection.seq = 0;
  detection.humans.push_back(output::testing::human_at(9, 2.0, -1.0));
  detection.humans.back().p_camera.reset();
  detection.humans.back().p = 0.6;
  auto heartbeat = output::testing::contract_heartbeat();
  heartbeat.seq = 1;
  heartbeat.shedding = true;
  auto restarted = output::testing::contract_detection();
  restarted.seq = 0;
  restarted.sent_ns = heartbeat.sent_ns + 5'000'000'000;
  restarted.alarm = false;
  restarted.humans.clear();

  LoopbackSocket client("::1");
  REQUIRE(client.ok());
  REQUIRE(client.send_to("::1", port, encoded(detection)));
  REQUIRE(client.send_to("::1", port, encoded(heartbeat)));
  REQUIRE(client.send_to("::1", port, encoded(restarted)));
  REQUIRE(listen.finish(10s) == 0);

  const auto lines = lines_of(listen.out());
  REQUIRE(lines.size() == 3);
  const auto clock = expected_clock(detection.stamp_ns);
  CHECK(lines[0] == "ugv1 #0 detection " + clock +
                        " ALARM 2 humans: id9 (2.00,-1.00) 2.2m -26.6\u00b0 p=0.60 laser, "
                        "id7 (6.40,1.92) 6.7m 16.7\u00b0 p=0.87 cam");
  CHECK(lines[1] ==
        "ugv1 #1 heartbeat laser ok camera ok 40.0 scans/s 60.0 frames/s 40.0 cycles/s dropped 0 scans 3 "
        "frames "
        "p99 6.20 ms SHEDDING");
  CHECK(lines[2] == "ugv1 #0 detection " + clock + " clear 0 humans");
  CHECK(listen.err().find("sender restarted (#1 then #0)") != std::string::npos);
}

TEST_CASE("output: listen stops cleanly on SIGTERM", "[output][listen]") {
  const auto port = output::testing::closed_port("127.0.0.1");
  ChildProcess listen({UGVWATCH_CLI_PATH, "listen", "--bind", "127.0.0.1:" + std::to_string(port)});
  REQUIRE(listen.started());
  REQUIRE(listen.wait_for_stderr("listening on", 10s));
  kill(listen.pid(), SIGTERM);
  CHECK(listen.finish(5s) == 0);
  CHECK(listen.err().find("0 datagrams printed") != std::string::npos);
}

TEST_CASE("output: listen refuses bad arguments with exit code 2", "[output][listen]") {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--bind", "localhost:5600"},
       "--bind: \"localhost:5600\": \"localhost\" is not an IPv4 or IPv6 address"},
      {{"--bind", "127.0.0.1"}, "--bind: \"127.0.0.1\" has no port"},
      {{"--bind", "127.0.0.1:70000"},
       "--bind: \"127.0.0.1:70000\": port \"70000\" is not a number from 0 to 65535"},
      {{"--join", "10.1.2.3"}, "--join: \"10.1.2.3\" is not a multicast group"},
      {{"--join", "ff02::1", "--bind", "127.0.0.1:5600"}, "are not of the same address family"},
      {{"--join", "239.255.0.1", "--interface", "nosuchif0"}, "--interface \"nosuchif0\": no such interface"},
      {{"--interface", "lo"}, "--interface: only used with --join"},
      {{"--count", "-3"}, "--count"},
  };
  for (const auto& [arguments, message] : cases) {
    std::vector<std::string> argv{UGVWATCH_CLI_PATH, "listen"};
    argv.insert(argv.end(), arguments.begin(), arguments.end());
    ChildProcess listen(argv);
    REQUIRE(listen.started());
    INFO(arguments[0] << " " << arguments[1]);
    CHECK(listen.finish(10s) == 2);
    CHECK(listen.err().find(message) != std::string::npos);
    CHECK(listen.out().empty());
  }
}
