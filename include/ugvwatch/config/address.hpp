// Addresses as they are written in the configuration: the laser's `tcp://HOST:PORT` or
// `serial:///dev/DEVICE` and the alarm destinations' `HOST:PORT`. Parsing only checks the syntax and classifies the address; no
// name is resolved here (that happens when the socket is opened, so a DNS outage at start-up is a
// connection problem, not a configuration error).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "ugvwatch/common/result.hpp"

namespace ugvwatch::config {

enum class HostKind { ipv4, ipv6, name };

struct HostPort {
  std::string host;  // dotted quad, IPv6 without brackets (may end in "%zone"), or a DNS name
  std::uint16_t port = 0;
  HostKind kind = HostKind::name;

  // "192.168.0.10:10940", "[::1]:5600", "ugv-base.local:5600".
  [[nodiscard]] std::string to_string() const;

  friend bool operator==(const HostPort&, const HostPort&) = default;
};

enum class LaserTransport { tcp, serial };

// The laser scanner's address: "tcp://HOST:PORT" (HOST is IPv4, [IPv6] or a host name), or
// "serial:///dev/ttyACM0", the SCIP 2.0 scanners on USB (CDC-ACM) or RS-232. The device path is
// kept as written, not resolved: a stable name (/dev/serial/by-id/...) is followed anew on every
// open, so it finds the scanner again under a new ttyACM number (docs/design.md, "Serial transport").
struct LaserAddress {
  HostPort endpoint{"192.168.0.10", 10940, HostKind::ipv4};
  LaserTransport transport = LaserTransport::tcp;
  std::string device;  // serial: the absolute path of the device node (or a link to it)

  [[nodiscard]] std::string to_string() const {
    return transport == LaserTransport::serial ? "serial://" + device : "tcp://" + endpoint.to_string();
  }

  friend bool operator==(const LaserAddress&, const LaserAddress&) = default;
};

// How a datagram to a destination is delivered. Only the limited broadcast 255.255.255.255 is
// known to be a broadcast from the address alone; a directed broadcast (192.168.0.255) depends on
// the netmask and is classified unicast, so a sender must enable SO_BROADCAST on IPv4 sockets for
// it to work. Host names are unicast.
enum class Delivery { unicast, broadcast, multicast };

struct UdpDestination {
  HostPort endpoint;
  Delivery delivery = Delivery::unicast;

  [[nodiscard]] std::string to_string() const { return endpoint.to_string(); }

  friend bool operator==(const UdpDestination&, const UdpDestination&) = default;
};

// The MQTT broker of the fleet output: "mqtt://HOST:PORT", or "mqtts://HOST:PORT" for TLS.
struct BrokerAddress {
  HostPort endpoint;
  bool tls = false;

  [[nodiscard]] std::string to_string() const { return (tls ? "mqtts://" : "mqtt://") + endpoint.to_string(); }

  friend bool operator==(const BrokerAddress&, const BrokerAddress&) = default;
};

// Each returns one error (with empty `where` and `key`) that says what is wrong with the text.
[[nodiscard]] Result<LaserAddress> parse_laser_address(std::string_view text);
[[nodiscard]] Result<UdpDestination> parse_udp_destination(std::string_view text);
[[nodiscard]] Result<BrokerAddress> parse_broker_url(std::string_view text);

// Whether a numeric address is the host's own loopback (127.0.0.0/8, ::1); a name is not.
[[nodiscard]] bool is_loopback(const HostPort& endpoint);

}  // namespace ugvwatch::config
