// The sender over real sockets, on loopback only: every destination is 127.0.0.1, ::1, the
// loopback broadcast 127.255.255.255 or a multicast group sent out on lo.
#include <resolv.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "output/loopback_socket.hpp"
#include "output/message_fixtures.hpp"
#include "support/thread_count.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/output/alarm_publisher.hpp"
#include "ugvwatch/output/datagram_receiver.hpp"
#include "ugvwatch/output/udp_sender.hpp"

using namespace ugvwatch;
using namespace ugvwatch::output;
using namespace std::chrono_literals;
using output::testing::LoopbackSocket;

namespace {

config::UdpDestination destination(const std::string& text) {
  auto parsed = config::parse_udp_destination(text);
  REQUIRE(parsed.ok());
  return parsed.value();
}

// Options sending to the given destinations, everything else as configured by default.
UdpSenderOptions to(std::initializer_list<std::string> destinations) {
  UdpSenderOptions options;
  for (const auto& text : destinations) options.destinations.push_back(destination(text));
  return options;
}

UdpSenderOptions with_interface(UdpSenderOptions options, std::string interface) {
  options.multicast_interface = std::move(interface);
  return options;
}

std::unique_ptr<UdpSender> open_sender(UdpSenderOptions options) {
  auto sender = UdpSender::open(std::move(options));
  INFO((sender.ok() ? std::string() : sender.error().message));
  REQUIRE(sender.ok());
  return std::move(sender).value();
}

}  // namespace

TEST_CASE("output: a datagram reaches 127.0.0.1 unchanged", "[output][sender]") {
  LoopbackSocket receiver("127.0.0.1");
  REQUIRE(receiver.ok());
  auto sender = open_sender(to({"127.0.0.1:" + std::to_string(receiver.port())}));
  const std::string datagram = R"({"v":1,"type":"heartbeat"})";
  CHECK(sender->send(datagram) == 1);
  CHECK(receiver.receive() == datagram);
  REQUIRE(sender->stats().size() == 1);
  CHECK(sender->stats()[0].sent == 1);
  CHECK(sender->stats()[0].errors == 0);
  CHECK(sender->stats()[0].address == "127.0.0.1:" + std::to_string(receiver.port()));
}

TEST_CASE("output: a datagram reaches ::1 unchanged", "[output][sender]") {
  LoopbackSocket receiver("::1");
  if (!receiver.ok()) {
    WARN("this machine has no IPv6 loopback; skipped");
    return;
  }
  auto sender = open_sender(to({"[::1]:" + std::to_string(receiver.port())}));
  const std::string datagram(1400, 'x');  // the contract's largest datagram in one piece
  CHECK(sender->send(datagram) == 1);
  CHECK(receiver.receive() == datagram);
  CHECK(sender->stats()[0].sent == 1);
}

TEST_CASE("output: a closed destination is counted and the others still receive", "[output][sender]") {
  LoopbackSocket first("127.0.0.1");
  LoopbackSocket second("::1");
  REQUIRE(first.ok());
  const bool ipv6 = second.ok();
  const auto closed = output::testing::closed_port("127.0.0.1");
  UdpSenderOptions options;
  options.destinations.push_back(destination("127.0.0.1:" + std::to_string(closed)));
  options.destinations.push_back(destination("127.0.0.1:" + std::to_string(first.port())));
  if (ipv6) {
    options.destinations.push_back(
        destination("[::1]:" + std::to_string(output::testing::closed_port("::1"))));
    options.destinations.push_back(destination("[::1]:" + std::to_string(second.port())));
  }
  auto sender = open_sender(options);

  constexpr int datagrams = 20;
  for (int i = 0; i < datagrams; ++i) {
    const auto text = "datagram " + std::to_string(i);
    sender->send(text);
    // Every datagram reaches the open ports, in order, whatever the closed ones report.
    CHECK(first.receive() == text);
    if (ipv6) CHECK(second.receive() == text);
  }
  // The port-unreachable replies come back asynchronously; give them a bounded time.
  const auto deadline = monotonic_ns() + 2'000'000'000;
  while (monotonic_ns() < deadline &&
         (sender->stats()[0].errors == 0 || (ipv6 && sender->stats()[2].errors == 0))) {
    sender->collect_errors();
    std::this_thread::sleep_for(10ms);
  }
  const auto stats = sender->stats();
  CHECK(stats[0].errors > 0);
  CHECK(stats[0].errors <= datagrams);
  CHECK(stats[0].last_error == std::strerror(ECONNREFUSED));
  CHECK(stats[1].sent == datagrams);
  CHECK(stats[1].errors == 0);
  CHECK(stats[1].last_error.empty());
  if (ipv6) {
    CHECK(stats[2].errors > 0);
    CHECK(stats[2].last_error == std::strerror(ECONNREFUSED));
    CHECK(stats[3].sent == datagrams);
    CHECK(stats[3].errors == 0);
  }
  CHECK(sender->total_errors() == stats[0].errors + (ipv6 ? stats[2].errors : 0));
}

TEST_CASE("output: broadcast is enabled on IPv4 (the loopback broadcast address)", "[output][sender]") {
  // Without SO_BROADCAST the kernel refuses this address with EACCES.
  LoopbackSocket receiver("127.255.255.255");
  if (!receiver.ok()) {
    WARN("cannot bind the loopback broadcast address 127.255.255.255; skipped");
    return;
  }
  auto sender = open_sender(to({"127.255.255.255:" + std::to_string(receiver.port())}));
  CHECK(sender->send("to everyone on lo") == 1);
  CHECK(receiver.receive() == "to everyone on lo");
  CHECK(sender->stats()[0].errors == 0);
}

TEST_CASE("output: multicast to 239.255.0.1 on the loopback interface", "[output][sender][multicast]") {
  // The group is joined and sent to on lo only, with one hop: nothing leaves the machine.
  auto bind_address = parse_bind_address("239.255.0.1:0");
  REQUIRE(bind_address.ok());
  auto interface = find_network_interface("lo");
  REQUIRE(interface.ok());
  auto group = parse_multicast_group("239.255.0.1");
  REQUIRE(group.ok());
  auto receiver = DatagramReceiver::open({*bind_address, *group, *interface});
  if (!receiver.ok()) {
    WARN("this machine refuses to join 239.255.0.1 on lo (" << receiver.error().message << "); skipped");
    return;
  }
  const auto port = (*receiver)->local_address().port();
  auto sender = open_sender(with_interface(to({"239.255.0.1:" + std::to_string(port)}), "lo"));
  REQUIRE(sender->stats()[0].destination == "239.255.0.1:" + std::to_string(port));
  sender->send("group datagram");
  const auto received = (*receiver)->receive(2000ms);
  REQUIRE(received.ok());
  if (!received->has_value()) {
    WARN("no multicast datagram came back on lo; this kernel does not loop multicast on lo; skipped");
    return;
  }
  CHECK((*received)->bytes == "group datagram");
  CHECK(sender->stats()[0].sent == 1);
}

TEST_CASE("output: opening refuses what cannot work, naming it", "[output][sender]") {
  SECTION("an interface that does not exist") {
    auto sender = UdpSender::open(with_interface(to({"239.255.0.1:5600"}), "nosuchif0"));
    REQUIRE_FALSE(sender.ok());
    CHECK(sender.error().message == "multicast_interface \"nosuchif0\": no such interface");
  }
  SECTION("an address no interface has") {
    auto sender = UdpSender::open(with_interface(to({"239.255.0.1:5600"}), "127.1.2.3"));
    REQUIRE_FALSE(sender.ok());
    CHECK(sender.error().message == "multicast_interface 127.1.2.3: no interface has this address");
  }
  SECTION("a hop count out of range") {
    auto options = to({"127.0.0.1:5600"});
    options.multicast_ttl = 256;
    auto sender = UdpSender::open(options);
    REQUIRE_FALSE(sender.ok());
    CHECK(sender.error().message == "multicast_ttl: 256 is not from 0 to 255");
  }
}

TEST_CASE("output: a name that does not resolve is retried in the background", "[output][sender]") {
  LoopbackSocket receiver("127.0.0.1");
  REQUIRE(receiver.ok());
  std::atomic<int> lookups{0};
  UdpSenderOptions options;
  options.destinations.push_back(destination("alarm-base:" + std::to_string(receiver.port())));
  options.destinations.push_back(destination("127.0.0.1:" + std::to_string(receiver.port())));
  options.resolve_retry_interval = 50ms;
  options.resolver = [&](const config::HostPort& endpoint) {
    // The name is unknown at first (DNS not up yet), then resolves to loopback.
    if (endpoint.kind == config::HostKind::name && lookups.fetch_add(1) < 2)
      return Resolution{{}, "cannot resolve alarm-base: Name or service not known"};
    return resolve_with_getaddrinfo({"127.0.0.1", endpoint.port, config::HostKind::ipv4});
  };
  auto sender = open_sender(options);
  CHECK(lookups == 1);
  CHECK(sender->stats()[0].address.empty());
  CHECK(sender->stats()[0].last_error == "cannot resolve alarm-base: Name or service not known");

  // The numeric destination receives every datagram; the named one once it resolves.
  int sent = 0;
  int named_received = 0;
  const auto deadline = monotonic_ns() + 3'000'000'000;
  while (monotonic_ns() < deadline && sender->stats()[0].sent == 0) {
    sender->send("d" + std::to_string(sent++));
    while (receiver.receive(20)) ++named_received;
    std::this_thread::sleep_for(20ms);
  }
  REQUIRE(sender->stats()[0].sent == 1);
  CHECK(lookups == 3);  // the one at open, one retry that failed, one that worked
  CHECK(sender->stats()[0].errors == static_cast<std::uint64_t>(sent - 1));
  CHECK(sender->stats()[0].address == "127.0.0.1:" + std::to_string(receiver.port()));
  CHECK(sender->stats()[1].sent == static_cast<std::uint64_t>(sent));
  while (receiver.receive(200)) ++named_received;
  CHECK(named_received == sent + 1);  // every datagram to the number, the last also to the name
}

TEST_CASE("output: closing the sender waits for a lookup under way, which a silent DNS server cannot stretch",
          "[output][sender][threads]") {
  // The lookup thread is joined, so none outlives the sender (or the process); that join is short
  // because the thread's own DNS lookups give up after 1 s per server. The server here is a real
  // UDP socket that never answers (glibc's resolver state is per thread, so pointing the lookup
  // thread at it changes nothing for anyone else).
  LoopbackSocket silent_dns("127.0.0.1");
  REQUIRE(silent_dns.ok());
  struct Lookup {
    std::atomic<int> calls{0};
    std::atomic<bool> started{false};
    std::atomic<bool> finished{false};
    std::string error;  // written before `finished`
  };
  auto lookup = std::make_shared<Lookup>();
  sockaddr_in server{};
  server.sin_family = AF_INET;
  server.sin_port = htons(silent_dns.port());
  server.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  UdpSenderOptions options = to({"alarm-base.invalid:5600"});
  options.resolve_retry_interval = 1ms;
  options.resolver = [lookup, server](const config::HostPort& endpoint) {
    // The first call is the sender's own, at open, on this test's thread: not through the silent server.
    if (lookup->calls.fetch_add(1) == 0) return Resolution{{}, "cannot resolve alarm-base.invalid: not yet"};
    // The thread's resolver as the sender set it up (initialised here if it did not), pointed at
    // the silent server.
    if ((_res.options & RES_INIT) == 0) res_init();
    _res.nscount = 1;
    _res.nsaddr_list[0] = server;
    lookup->started = true;
    auto resolution = resolve_with_getaddrinfo(endpoint);
    lookup->error = resolution.error;
    lookup->finished = true;
    return resolution;
  };
  const auto threads_before = ugvwatch::testing::thread_count();
  auto sender = open_sender(options);
  const auto deadline = monotonic_ns() + 2'000'000'000;
  while (!lookup->started && monotonic_ns() < deadline) {
    sender->send("x");
    std::this_thread::sleep_for(2ms);
  }
  REQUIRE(lookup->started);
  const auto start = std::chrono::steady_clock::now();
  sender.reset();
  const auto took = std::chrono::steady_clock::now() - start;
  CHECK(took < 2500ms);  // 1 s against the one silent server, not resolv.conf's 5 s twice
  CHECK(ugvwatch::testing::thread_count_settles_at(threads_before, 200ms));
  REQUIRE(lookup->finished);  // the destructor waited for it
  CHECK_THAT(lookup->error, Catch::StartsWith("cannot resolve alarm-base.invalid"));
}

TEST_CASE("output: localhost resolves through getaddrinfo to a loopback address", "[output][sender]") {
  const auto resolution = resolve_with_getaddrinfo({"localhost", 5600, config::HostKind::name});
  if (resolution.addresses.empty()) {
    WARN("localhost does not resolve here: " << resolution.error);
    return;
  }
  for (const auto& address : resolution.addresses) {
    const auto text = address.to_string();
    CHECK((text == "127.0.0.1:5600" || text == "[::1]:5600"));
  }
}

TEST_CASE("output: detections and heartbeats share one sequence counter", "[output][sender][publisher]") {
  LoopbackSocket receiver("127.0.0.1");
  REQUIRE(receiver.ok());
  std::int64_t now = 1765700000000000000;
  AlarmPublisher publisher("ugv7", open_sender(to({"127.0.0.1:" + std::to_string(receiver.port())})),
                           [&] { return now += 1000; });
  auto detection = output::testing::contract_detection();
  auto heartbeat = output::testing::contract_heartbeat();
  REQUIRE(publisher.publish(detection).ok());
  REQUIRE(publisher.publish(heartbeat).ok());
  // A message that cannot be encoded is not sent and takes no number.
  auto broken = detection;
  broken.humans[0].x = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(publisher.publish(broken).ok());
  REQUIRE(publisher.publish(detection).ok());
  CHECK(publisher.next_seq() == 3);

  const char* types[] = {"detection", "heartbeat", "detection"};
  for (std::uint64_t seq = 0; seq < 3; ++seq) {
    const auto text = receiver.receive();
    REQUIRE(text.has_value());
    const auto datagram = nlohmann::json::parse(*text);
    CHECK(datagram["seq"] == seq);
    CHECK(datagram["type"] == types[seq]);
    CHECK(datagram["node"] == "ugv7");
    CHECK(datagram["sent_ns"].get<std::int64_t>() > 1765700000000000000);
  }
  CHECK_FALSE(receiver.receive(100).has_value());
}
