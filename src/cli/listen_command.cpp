// ugvwatch listen: the alarm client. Receives the UDP/JSON datagrams of docs/alarms.md, checks each
// against the schema, prints one line per datagram (or the JSON itself with --json) and reports on
// stderr what a receiver must notice: invalid datagrams, lost ones, and senders that restarted.
// With --mqtt it subscribes to the node topics of a broker instead (docs/mqtt.md) and prints the
// same; each topic carries its own `seq`, so loss and restarts are judged per topic.
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <variant>

#include "interrupt.hpp"
#include "subcommands.hpp"
#include "ugvwatch/config/address.hpp"
#include "ugvwatch/mqtt/mqtt_subscriber.hpp"
#include "ugvwatch/output/datagram_parser.hpp"
#include "ugvwatch/output/datagram_receiver.hpp"
#include "ugvwatch/output/message_line.hpp"
#include "ugvwatch/output/sequence_tracker.hpp"
#include "ugvwatch/wiring/mqtt_options.hpp"

namespace ugvwatch::cli {

namespace {

struct Options {
  std::string bind = "0.0.0.0:5600";
  bool bind_given = false;
  bool json = false;
  std::int64_t count = 0;
  std::string join;
  std::string interface;
  std::string mqtt;  // broker URL; "" = UDP
  std::string node = "+";
  std::string username;
  std::string password_file;
  std::string ca_file;
};

struct Totals {
  std::uint64_t printed = 0;
  std::uint64_t invalid = 0;
};

// JSON allows whitespace between tokens and no raw line break inside a string, so line breaks of
// a pretty-printed datagram can become spaces: one datagram, one line, same JSON.
void print_json_line(std::string_view datagram, std::string& line) {
  line.assign(datagram);
  for (auto& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  line.push_back('\n');
  std::fwrite(line.data(), 1, line.size(), stdout);
}

void report_sequence(const output::SequenceEvent& event, const std::string& sender) {
  using Kind = output::SequenceEvent::Kind;
  switch (event.kind) {
    case Kind::first:
    case Kind::next:
      return;
    case Kind::gap:
      std::cerr << "listen: " << sender << ": " << event.missing
                << (event.missing == 1 ? " datagram" : " datagrams") << " lost between #" << event.previous
                << " and #" << event.seq << "\n";
      return;
    case Kind::late:
      std::cerr << "listen: " << sender << ": #" << event.seq << " arrived late\n";
      return;
    case Kind::duplicate:
      std::cerr << "listen: " << sender << ": #" << event.seq << " arrived again\n";
      return;
    case Kind::restart:
      std::cerr << "listen: " << sender << ": sender restarted (#" << event.previous << " then #" << event.seq
                << ")\n";
      return;
  }
}

// Prints one received document; false when standard output failed.
bool print_document(const output::AlarmMessage& message, std::string_view text, const Options& o, std::string& line) {
  if (o.json) {
    print_json_line(text, line);
  } else {
    line = output::message_line(message);
    line.push_back('\n');
    std::fwrite(line.data(), 1, line.size(), stdout);
  }
  std::fflush(stdout);
  return std::ferror(stdout) == 0;
}

std::tuple<std::string_view, std::uint64_t, std::int64_t> stream_fields(const output::AlarmMessage& message) {
  return std::visit(
      [](const auto& m) { return std::tuple<std::string_view, std::uint64_t, std::int64_t>(m.node, m.seq, m.sent_ns); },
      message);
}

int receive_loop(output::DatagramReceiver& receiver, const Options& o, Totals& totals) {
  output::SequenceTracker tracker;
  std::string line;
  const auto wanted = static_cast<std::uint64_t>(o.count);
  while (!interrupted() && (o.count <= 0 || totals.printed < wanted)) {
    auto received = receiver.receive(std::chrono::milliseconds(200));
    if (!received) {
      std::cerr << "ugvwatch listen: " << received.error().message << "\n";
      return 1;
    }
    if (!received->has_value()) continue;
    const auto& datagram = **received;
    const auto source = datagram.source.to_string();
    if (datagram.cut) {
      ++totals.invalid;
      std::cerr << "listen: invalid datagram from " << source << ": datagram: larger than 64 KiB\n";
      continue;
    }
    const auto parsed = output::parse_datagram(datagram.bytes);
    if (!parsed) {
      ++totals.invalid;
      std::cerr << "listen: invalid datagram from " << source << ": " << parsed.error().to_string() << "\n";
      continue;
    }
    const auto& message = *parsed;
    const auto [node, seq, sent_ns] = stream_fields(message);
    report_sequence(tracker.observe(node, source, seq, sent_ns), std::string(node) + " (" + source + ")");
    if (!print_document(message, datagram.bytes, o, line)) {
      std::cerr << "ugvwatch listen: cannot write to standard output\n";
      return 1;
    }
    ++totals.printed;
  }
  return 0;
}

int run_mqtt(const Options& o) {
  auto url = config::parse_broker_url(o.mqtt);
  if (!url) {
    std::cerr << "ugvwatch listen: --mqtt: " << url.errors().front().message << "\n";
    return 2;
  }
  const bool node_ok = o.node == "+" || (!o.node.empty() && o.node.find_first_of("/+#") == std::string::npos);
  if (!node_ok) {
    std::cerr << "ugvwatch listen: --node: \"" << o.node << "\" is not a node name or \"+\" (all nodes)\n";
    return 2;
  }
  mqtt::BrokerOptions broker;
  broker.host = url.value().endpoint.host;
  broker.port = url.value().endpoint.port;
  broker.tls = url.value().tls;
  broker.username = o.username;
  broker.ca_file = o.ca_file;
  if (!o.password_file.empty()) {
    auto password = wiring::read_password_file(o.password_file, "--password-file");
    if (!password) {
      std::cerr << "ugvwatch listen: " << password.error().message << "\n";
      return 2;
    }
    broker.password = std::move(password).value();
  }

  output::SequenceTracker tracker;
  Totals totals;
  std::string line;
  bool output_failed = false;
  const auto wanted = static_cast<std::uint64_t>(o.count);
  const auto on_message = [&](const mqtt::ReceivedMessage& m) {
    // One poll may deliver many: --count N prints N, not what else came in the same round.
    if (o.count > 0 && totals.printed >= wanted) return;
    // ugvwatch/<node>/<detection|heartbeat|status>
    const auto last = m.topic.rfind('/');
    const auto kind = last == std::string_view::npos ? std::string_view() : m.topic.substr(last + 1);
    if (kind == "status") {
      const auto first = m.topic.find('/');
      const auto node = m.topic.substr(first + 1, last - first - 1);
      std::cerr << "listen: " << node << " is " << m.payload << (m.retained ? " (retained)" : "") << std::endl;
      return;
    }
    const auto parsed = output::parse_datagram(m.payload);
    if (!parsed) {
      ++totals.invalid;
      std::cerr << "listen: invalid message on " << m.topic << ": " << parsed.error().to_string() << "\n";
      return;
    }
    const auto [node, seq, sent_ns] = stream_fields(*parsed);
    const std::string topic(m.topic);
    report_sequence(tracker.observe(node, topic, seq, sent_ns), std::string(node) + " (" + topic + ")");
    if (!print_document(*parsed, m.payload, o, line)) output_failed = true;
    ++totals.printed;
  };
  const auto on_state = [&](bool connected, const std::string& reason) {
    if (connected) {
      std::cerr << "listen: connected to " << broker.url() << ", subscribed to ugvwatch/" << o.node << "/#" << std::endl;
    } else {
      std::cerr << "listen: " << reason << "; retrying" << std::endl;
    }
  };
  auto subscriber = mqtt::MqttSubscriber::create(broker, o.node, on_message, on_state);
  if (!subscriber) {
    std::cerr << "ugvwatch listen: " << subscriber.error().message << "\n";
    return 1;
  }
  install_interrupt_handlers();
  while (!interrupted() && !output_failed && (o.count <= 0 || totals.printed < wanted)) {
    (*subscriber)->poll(std::chrono::milliseconds(200));
  }
  if (output_failed) {
    std::cerr << "ugvwatch listen: cannot write to standard output\n";
    return 1;
  }
  std::cerr << "listen: " << totals.printed << " messages printed, " << totals.invalid << " invalid\n";
  return 0;
}

int run(Options o) {
  if (!o.mqtt.empty()) {
    if (o.bind_given || !o.join.empty()) {
      std::cerr << "ugvwatch listen: --mqtt: not with --bind or --join (those are for the UDP datagrams)\n";
      return 2;
    }
    return run_mqtt(o);
  }
  if (o.node != "+" || !o.username.empty() || !o.password_file.empty() || !o.ca_file.empty()) {
    std::cerr << "ugvwatch listen: --node, --username, --password-file and --ca-file are only used with --mqtt\n";
    return 2;
  }
  std::optional<output::SocketAddress> group;
  if (!o.join.empty()) {
    auto parsed = output::parse_multicast_group(o.join);
    if (!parsed) {
      std::cerr << "ugvwatch listen: --join: " << parsed.error().message << "\n";
      return 2;
    }
    group = *parsed;
    // An IPv6 group needs an IPv6 socket: the default bind follows the group's family.
    if (!o.bind_given && group->family() == AF_INET6) o.bind = "[::]:5600";
  } else if (!o.interface.empty()) {
    std::cerr << "ugvwatch listen: --interface: only used with --join\n";
    return 2;
  }
  auto bind = output::parse_bind_address(o.bind);
  if (!bind) {
    std::cerr << "ugvwatch listen: --bind: " << bind.error().message << "\n";
    return 2;
  }
  if (group && group->family() != bind->family()) {
    std::cerr << "ugvwatch listen: --join: the group " << o.join << " and --bind " << o.bind
              << " are not of the same address family (IPv4 and IPv6)\n";
    return 2;
  }
  auto interface = output::find_network_interface(o.interface);
  if (!interface) {
    std::cerr << "ugvwatch listen: --" << interface.error().message << "\n";
    return 2;
  }
  auto receiver = output::DatagramReceiver::open({*bind, group, *interface});
  if (!receiver) {
    std::cerr << "ugvwatch listen: " << receiver.error().message << "\n";
    return 1;
  }
  install_interrupt_handlers();
  std::cerr << "listen: listening on " << (*receiver)->local_address().to_string();
  if (group) std::cerr << ", member of " << o.join;
  std::cerr << std::endl;

  Totals totals;
  const int status = receive_loop(**receiver, o, totals);
  std::cerr << "listen: " << totals.printed << " datagrams printed, " << totals.invalid << " invalid\n";
  return status;
}

}  // namespace

Runner add_listen(CLI::App& app) {
  auto options = std::make_shared<Options>();
  auto* sub = app.add_subcommand("listen", "Receive the alarm datagrams (UDP/JSON), validate and print them");
  sub->add_option("--bind", options->bind, "local ADDR:PORT to receive on, e.g. 0.0.0.0:5600 or [::]:5600")
      ->capture_default_str()
      ->each([options](const std::string&) { options->bind_given = true; });
  sub->add_flag("--json", options->json, "print each valid datagram as its JSON text, one per line");
  sub->add_option("--count", options->count, "exit 0 after N valid datagrams (0: until interrupted)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--join", options->join, "join this multicast group (e.g. 239.255.0.1 or ff02::1%eth0)");
  sub->add_option("--interface", options->interface,
                  "with --join: the interface to join on (name or IPv4 address)");
  sub->add_option("--mqtt", options->mqtt,
                  "subscribe to this MQTT broker instead (mqtt://HOST:PORT or mqtts://HOST:PORT)");
  sub->add_option("--node", options->node, "with --mqtt: the node (node.name) to follow, or + for all")
      ->capture_default_str();
  sub->add_option("--username", options->username, "with --mqtt: the user name for the broker");
  sub->add_option("--password-file", options->password_file, "with --mqtt: a file holding the password");
  sub->add_option("--ca-file", options->ca_file, "with mqtts://: the CA certificates (PEM) of the broker");
  return [options] { return run(*options); };
}

}  // namespace ugvwatch::cli
