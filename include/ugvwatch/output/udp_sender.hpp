// Sends each datagram to every configured destination (unicast, broadcast, multicast; IPv4 and
// IPv6) without ever blocking: one non-blocking UDP socket per address family, so that a slow or
// absent receiver costs a counter, not a stalled output thread. A destination that is down (no
// route, ICMP port unreachable, full send buffer) is counted on its own line and never keeps the
// others from receiving. Host names are resolved when the sender opens and, after a failure, again
// in the background at most once per retry interval.
//
// Not thread-safe: one output thread owns the sender (a background thread only resolves names).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ugvwatch/config/address.hpp"
#include "ugvwatch/output/result.hpp"
#include "ugvwatch/output/socket_address.hpp"

namespace ugvwatch::output {

// What a name resolves to, in the resolver's order of preference, or why it does not.
struct Resolution {
  std::vector<SocketAddress> addresses;
  std::string error;  // set when `addresses` is empty
};

// Resolves a destination; the default uses getaddrinfo (numeric hosts without any lookup). It is
// called from a background thread that the sender joins when it is destroyed, waiting for a
// lookup under way: a resolver must return in bounded time (the default's DNS lookups on that
// thread give up after 1 s per name server, docs/reliability.md).
using Resolver = std::function<Resolution(const config::HostPort&)>;
[[nodiscard]] Resolution resolve_with_getaddrinfo(const config::HostPort& endpoint);

struct UdpSenderOptions {
  std::vector<config::UdpDestination> destinations;
  int multicast_ttl = 1;            // hops: IPv4 IP_MULTICAST_TTL and IPv6 IPV6_MULTICAST_HOPS
  std::string multicast_interface;  // name ("eth0") or IPv4 address of an interface; "" = the kernel's
  std::chrono::milliseconds resolve_retry_interval{5000};
  Resolver resolver;  // empty: resolve_with_getaddrinfo
  // What a destination is called in the log lines of its delivery errors; "": they are counted
  // only (an output whose receiver is absent as a rule, as the debug stream's viewer).
  std::string log_name = "alarm destination";
};

struct DestinationStats {
  std::string destination;   // as configured, "HOST:PORT"
  std::string address;       // what it resolved to, "" while unresolved
  std::uint64_t sent = 0;    // datagrams the kernel accepted for it
  std::uint64_t errors = 0;  // datagrams not sent, and delivery errors reported back (ICMP)
  std::string last_error;    // "" until the first error
};

class UdpSender {
 public:
  // Fails only for what cannot get better by waiting: no socket for a family that a numeric
  // destination needs, or a multicast interface that does not exist or cannot be used.
  static Result<std::unique_ptr<UdpSender>> open(UdpSenderOptions options);
  ~UdpSender();
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;

  // Hands the datagram to the kernel for every destination; returns how many accepted it.
  std::size_t send(std::string_view datagram);

  // Reads the delivery errors that arrived since (ICMP port or host unreachable) into the
  // counters of the destinations they concern. send() does this too; call it before reading
  // stats() when no datagram has been sent for a while.
  void collect_errors();

  [[nodiscard]] std::span<const DestinationStats> stats() const;
  [[nodiscard]] std::uint64_t total_errors() const;

 private:
  class Impl;
  explicit UdpSender(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace ugvwatch::output
