// `ugvwatch view` on a running daemon (docs/view.md, "A running daemon"): `ugvwatch sim`,
// `ugvwatchd` with view.stream set and `ugvwatch view --stream` as processes, as a user runs them;
// a WebSocket client and headless Chromium (where installed) on the page. The viewer relays the
// daemon's stream and nothing else: a garbage datagram on its port is logged and not shown.
//
// Cost: the three processes' start (2-4 s), two seconds of cycles, one Chromium run (3-6 s).
#include <sys/socket.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <nlohmann/json.hpp>
#include <regex>

#include "chromium.hpp"
#include "support/child_process.hpp"
#include "support/sim_process.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/output/datagram_receiver.hpp"
#include "ugvwatch/output/udp_sender.hpp"
#include "web_client.hpp"

namespace {
using namespace std::chrono_literals;
using ugvwatch::testing::ChildProcess;

// The port in the first match of `pattern` (one group) in `text`.
std::uint16_t port_in(const std::string& text, const std::string& pattern) {
  std::smatch match;
  if (!std::regex_search(text, match, std::regex(pattern))) return 0;
  return static_cast<std::uint16_t>(std::stoi(match[1].str()));
}

void send_datagram(std::uint16_t port, const std::string& bytes) {
  ugvwatch::output::UdpSenderOptions o;
  o.destinations = {ugvwatch::config::parse_udp_destination("127.0.0.1:" + std::to_string(port)).value()};
  auto sender = ugvwatch::output::UdpSender::open(std::move(o)).value();
  sender->send(bytes);
}
}  // namespace

TEST_CASE("ugvwatch view --stream: the page shows a running daemon's cycles, and nothing else",
          "[view][live][process]") {
  ugvwatch::testing::SimProcess sim;
  ChildProcess viewer({UGVWATCH_CLI_PATH, "view", "--stream", "127.0.0.1:0", "--bind", "127.0.0.1:0"});
  REQUIRE(viewer.wait_for_stdout("/\n", 20s));
  REQUIRE(viewer.wait_for_stderr(")\n", 5s));
  const auto page_port = port_in(viewer.out(), R"(view: http://127\.0\.0\.1:([0-9]+)/)");
  const auto stream_port = port_in(viewer.err(), R"(debug stream on 127\.0\.0\.1:([0-9]+))");
  REQUIRE(page_port != 0);
  REQUIRE(stream_port != 0);

  // A datagram that is not the daemon's: refused with a line in the log, never relayed.
  send_datagram(stream_port, R"({"type":"heartbeat","seq":1})");
  REQUIRE(viewer.wait_for_stderr("is not a debug-stream message", 5s));

  ugvwatch::testing::TempDir dir;
  ugvwatch::output::ReceiverOptions alarm_options;  // the daemon's alarms go here, unread
  alarm_options.bind = ugvwatch::output::parse_bind_address("127.0.0.1:0").value();
  const auto alarms = ugvwatch::output::DatagramReceiver::open(alarm_options).value();
  const auto alarm_port = std::to_string(alarms->local_address().port());
  ChildProcess daemon(
      {UGVWATCH_DAEMON_PATH, "--set", "laser.address=\"" + sim.address() + "\"", "--set",
       "camera.backend=\"none\"", "--set", "alarm.destinations=[\"127.0.0.1:" + alarm_port + "\"]", "--set",
       "alarm.send_empty=true", "--set",
       "laser_model.path=\"" + std::string(UGVWATCH_SOURCE_DIR) + "/models/laser-model-sim.txt\"", "--set",
       "laser_model.threshold=0.5", "--set",
       "view.stream=\"127.0.0.1:" + std::to_string(stream_port) + "\""});
  REQUIRE(daemon.wait_for_stderr("view: debug stream to 127.0.0.1:" + std::to_string(stream_port), 10s));
  REQUIRE(viewer.wait_for_stderr("receiving the debug stream of 127.0.0.1:", 10s));

  // The page's WebSocket: cycles of a live stream, in order, numbered as the daemon's datagrams.
  std::int64_t last_seq = -1;
  std::size_t cycles = 0;
  std::size_t with_humans = 0;
  {
    ugvwatch::testing::WsClient ws(page_port);
    REQUIRE(ws.open());
    while (cycles < 60) {
      const auto m = ws.read();
      REQUIRE(m);
      const auto j = nlohmann::json::parse(*m);
      REQUIRE(j["type"] == "cycle");  // no camera: no images, and the refused datagram is not here
      CHECK(j["replay"].is_null());
      CHECK(j["points"].size() > 200);
      REQUIRE(j["seq"].is_number());
      const auto seq = j["seq"].get<std::int64_t>();
      CHECK(seq > last_seq);
      last_seq = seq;
      ++cycles;
      if (!j["humans"].empty()) ++with_humans;
    }
  }
  CHECK(with_humans > 0);

  if (const auto chromium = ugvwatch::testing::find_chromium()) {
    const auto dumped = ugvwatch::testing::dump_dom(*chromium, dir.path() / "profile",
                                                    "http://127.0.0.1:" + std::to_string(page_port) + "/");
    REQUIRE(dumped.exit_status == 0);
    const auto& dom = dumped.dom;
    INFO("DOM: " << dom.substr(0, 600));
    const auto points = ugvwatch::testing::body_attribute(dom, "data-points");
    const auto seq = ugvwatch::testing::body_attribute(dom, "data-seq");
    REQUIRE(points);
    REQUIRE(seq);
    CHECK(*points > 200);
    CHECK(*seq > last_seq);  // cycles went on after the WebSocket client left
  } else {
    WARN(
        "chromium not found on PATH: the page is checked over its WebSocket only (tools/install-deps "
        "installs it)");
  }

  ::kill(daemon.pid(), SIGTERM);
  CHECK(daemon.finish(10s) == 0);
  ::kill(viewer.pid(), SIGTERM);
  CHECK(viewer.finish(10s) == 0);
}
