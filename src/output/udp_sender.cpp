#include "ugvwatch/output/udp_sender.hpp"

#include <arpa/inet.h>
#include <linux/errqueue.h>
#include <netdb.h>
#include <sys/socket.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <optional>

#include "background_resolver.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/common/repeat_limiter.hpp"
#include "ugvwatch/output/network_interface.hpp"
#include "ugvwatch/common/unique_fd.hpp"

namespace ugvwatch::output {
namespace {

using ugvwatch::UniqueFd;

std::string system_error_text(int error) {
  return std::strerror(error);
}

// A socket of one address family, or why there is none.
struct FamilySocket {
  UniqueFd fd;
  std::string unavailable;  // why fd is not valid
};

Result<bool> set_option(int fd, int level, int name, int value, std::string_view what) {
  if (setsockopt(fd, level, name, &value, sizeof(value)) != 0)
    return Error{std::string(what) + ": " + system_error_text(errno)};
  return true;
}

// IPv4: broadcast allowed (a directed broadcast looks like unicast), ICMP errors queued per
// datagram (an unconnected socket otherwise never hears of them), multicast hops and interface.
Result<bool> configure_ipv4(int fd, const UdpSenderOptions& options, const NetworkInterface& interface) {
  if (auto r = set_option(fd, SOL_SOCKET, SO_BROADCAST, 1, "SO_BROADCAST"); !r) return r;
  if (auto r = set_option(fd, SOL_IP, IP_RECVERR, 1, "IP_RECVERR"); !r) return r;
  if (auto r = set_option(fd, IPPROTO_IP, IP_MULTICAST_TTL, options.multicast_ttl, "multicast_ttl"); !r)
    return r;
  if (interface.index != 0) {
    ip_mreqn request{};
    request.imr_ifindex = static_cast<int>(interface.index);
    if (interface.ipv4_address) request.imr_address = *interface.ipv4_address;
    if (setsockopt(fd, IPPROTO_IP, IP_MULTICAST_IF, &request, sizeof(request)) != 0)
      return Error{"multicast_interface " + options.multicast_interface + ": " + system_error_text(errno)};
  }
  return true;
}

Result<bool> configure_ipv6(int fd, const UdpSenderOptions& options, const NetworkInterface& interface) {
  // IPv4 goes through its own socket, so IPv4-mapped addresses never reach this one.
  if (auto r = set_option(fd, IPPROTO_IPV6, IPV6_V6ONLY, 1, "IPV6_V6ONLY"); !r) return r;
  if (auto r = set_option(fd, SOL_IPV6, IPV6_RECVERR, 1, "IPV6_RECVERR"); !r) return r;
  if (auto r = set_option(fd, IPPROTO_IPV6, IPV6_MULTICAST_HOPS, options.multicast_ttl, "multicast_ttl"); !r)
    return r;
  if (interface.index != 0)
    if (auto r = set_option(fd, IPPROTO_IPV6, IPV6_MULTICAST_IF, static_cast<int>(interface.index),
                            "multicast_interface " + options.multicast_interface);
        !r)
      return r;
  return true;
}

}  // namespace

Resolution resolve_with_getaddrinfo(const config::HostPort& endpoint) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_flags = AI_NUMERICSERV;
  if (endpoint.kind != config::HostKind::name) hints.ai_flags |= AI_NUMERICHOST;
  addrinfo* list = nullptr;
  const auto port = std::to_string(endpoint.port);
  Resolution result;
  if (const int status = getaddrinfo(endpoint.host.c_str(), port.c_str(), &hints, &list); status != 0) {
    result.error = "cannot resolve " + endpoint.host + ": " +
                   (status == EAI_SYSTEM ? system_error_text(errno) : std::string(gai_strerror(status)));
    return result;
  }
  for (const addrinfo* entry = list; entry != nullptr; entry = entry->ai_next)
    if (auto address = SocketAddress::from_sockaddr(entry->ai_addr, entry->ai_addrlen))
      result.addresses.push_back(*address);
  freeaddrinfo(list);
  if (result.addresses.empty())
    result.error = "cannot resolve " + endpoint.host + ": no IPv4 or IPv6 address";
  return result;
}

class UdpSender::Impl {
 public:
  struct Destination {
    config::UdpDestination configured;
    std::optional<SocketAddress> address;
    std::int64_t next_resolve_ns = 0;  // monotonic: no new lookup before this
    bool lookup_pending = false;
  };

  UdpSenderOptions options;
  FamilySocket ipv4;
  FamilySocket ipv6;
  std::vector<Destination> destinations;
  std::vector<DestinationStats> stats;
  std::vector<RepeatLimiter> error_logs;  // one per destination
  std::uint64_t total_errors = 0;
  detail::BackgroundResolver resolver;
  std::vector<std::pair<std::size_t, Resolution>> answers;
  std::array<char, 512> control{};
  std::array<char, 64> payload{};

  explicit Impl(UdpSenderOptions o) : options(std::move(o)), resolver(options.resolver) {
    answers.reserve(options.destinations.size());
  }

  FamilySocket& socket_for(int family) { return family == AF_INET ? ipv4 : ipv6; }

  void record_error(std::size_t index, std::string_view message) {
    stats[index].last_error.assign(message);  // same text again: the buffer is reused, nothing allocated
    count_error(index);
  }

  // A destination that fails fails every datagram, 40 a second: each is counted, the first is
  // logged at once and then one line per interval per destination, so that one failing
  // destination neither floods the log nor hides another's (docs/reliability.md, "Logs").
  void count_error(std::size_t index) {
    ++stats[index].errors;
    ++total_errors;
    auto& log = error_logs[index];
    if (!options.log_name.empty() && log.admit(monotonic_ns()))
      spdlog::warn("{} {}: datagram not delivered: {}{}", options.log_name, stats[index].destination,
                   stats[index].last_error, log.note());
  }

  // Takes the first address that has a socket of its family.
  void apply(std::size_t index, const Resolution& resolution) {
    auto& d = destinations[index];
    d.lookup_pending = false;
    if (resolution.addresses.empty()) {
      stats[index].last_error = resolution.error;
      return;
    }
    std::string why;
    for (const auto& address : resolution.addresses) {
      if (socket_for(address.family()).fd.valid()) {
        d.address = address;
        stats[index].address = address.to_string();
        return;
      }
      why = socket_for(address.family()).unavailable;
    }
    stats[index].last_error = "resolved, but no usable socket: " + why;
  }

  // Asks again for a name whose address failed or is missing, at most once per retry interval.
  void look_up_later(std::size_t index) {
    auto& d = destinations[index];
    if (d.lookup_pending) return;
    const auto now = monotonic_ns();
    if (now < d.next_resolve_ns) return;
    d.lookup_pending = true;
    d.next_resolve_ns = now + std::chrono::nanoseconds(options.resolve_retry_interval).count();
    resolver.request(index, d.configured.endpoint);
  }

  void collect_answers() {
    resolver.take(answers);
    for (const auto& [index, resolution] : answers) apply(index, resolution);
  }

  void attribute(const SocketAddress& where, int error) {
    for (std::size_t i = 0; i < destinations.size(); ++i) {
      if (!destinations[i].address || !(*destinations[i].address == where)) continue;
      record_error(i, std::strerror(error));
      if (destinations[i].configured.endpoint.kind == config::HostKind::name) look_up_later(i);
      return;
    }
  }

  // Reads the socket's error queue: each entry is a datagram that the kernel, or an ICMP message
  // from the network, reported undeliverable, addressed to the destination it was sent to.
  // Returns how many entries were read.
  int drain_errors(int fd) {
    int drained = 0;
    // Bounded: a flood of ICMP must not keep the output thread here.
    for (; drained < 256; ++drained) {
      sockaddr_storage name{};
      iovec io{payload.data(), payload.size()};
      msghdr message{};
      message.msg_name = &name;
      message.msg_namelen = sizeof(name);
      message.msg_iov = &io;
      message.msg_iovlen = 1;
      message.msg_control = control.data();
      message.msg_controllen = control.size();
      if (recvmsg(fd, &message, MSG_ERRQUEUE | MSG_DONTWAIT) < 0) break;
      const auto where =
          SocketAddress::from_sockaddr(reinterpret_cast<const sockaddr*>(&name), message.msg_namelen);
      for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
        const bool v4 = c->cmsg_level == SOL_IP && c->cmsg_type == IP_RECVERR;
        const bool v6 = c->cmsg_level == SOL_IPV6 && c->cmsg_type == IPV6_RECVERR;
        if (!v4 && !v6) continue;
        sock_extended_err extended{};
        std::memcpy(&extended, CMSG_DATA(c), sizeof(extended));
        if (where) attribute(*where, static_cast<int>(extended.ee_errno));
      }
    }
    return drained;
  }

  void collect_errors() {
    if (ipv4.fd.valid()) drain_errors(ipv4.fd.get());
    if (ipv6.fd.valid()) drain_errors(ipv6.fd.get());
  }

  bool send_to(std::size_t index, std::string_view datagram) {
    auto& d = destinations[index];
    if (!d.address) {
      // The lookup's own error stays as the last error: it says why.
      if (stats[index].last_error.empty())
        record_error(index, "not resolved yet");
      else
        count_error(index);
      look_up_later(index);
      return false;
    }
    const auto& family = socket_for(d.address->family());
    if (!family.fd.valid()) {
      record_error(index, family.unavailable);
      return false;
    }
    for (int attempt = 0; attempt < 2; ++attempt) {
      if (sendto(family.fd.get(), datagram.data(), datagram.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
                 d.address->get(), d.address->length()) >= 0) {
        ++stats[index].sent;
        return true;
      }
      const int error = errno;
      // A pending ICMP error of an earlier datagram (possibly to another destination) fails the
      // next send on the shared socket; once the queue is read, that send goes through.
      if (attempt == 0 && error != EAGAIN && error != EWOULDBLOCK && drain_errors(family.fd.get()) > 0)
        continue;
      record_error(index, std::strerror(error));
      if (error != EAGAIN && error != EWOULDBLOCK && d.configured.endpoint.kind == config::HostKind::name)
        look_up_later(index);
      return false;
    }
    return false;
  }
};

Result<std::unique_ptr<UdpSender>> UdpSender::open(UdpSenderOptions options) {
  if (options.multicast_ttl < 0 || options.multicast_ttl > 255)
    return Error{"multicast_ttl: " + std::to_string(options.multicast_ttl) + " is not from 0 to 255"};
  if (!options.resolver) options.resolver = resolve_with_getaddrinfo;
  auto interface = find_network_interface(options.multicast_interface);
  if (!interface) return Error{"multicast_" + interface.error().message};

  auto impl = std::make_unique<Impl>(std::move(options));
  const auto& o = impl->options;
  impl->ipv4.fd = UniqueFd(socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!impl->ipv4.fd.valid())
    impl->ipv4.unavailable = "no IPv4 socket: " + system_error_text(errno);
  else if (auto r = configure_ipv4(impl->ipv4.fd.get(), o, *interface); !r)
    return Error{"IPv4 socket: " + r.error().message};
  impl->ipv6.fd = UniqueFd(socket(AF_INET6, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!impl->ipv6.fd.valid())
    impl->ipv6.unavailable = "no IPv6 socket: " + system_error_text(errno);
  else if (auto r = configure_ipv6(impl->ipv6.fd.get(), o, *interface); !r)
    return Error{"IPv6 socket: " + r.error().message};

  for (const auto& configured : o.destinations) {
    const bool numeric = configured.endpoint.kind != config::HostKind::name;
    const int family = configured.endpoint.kind == config::HostKind::ipv4 ? AF_INET : AF_INET6;
    if (numeric && !impl->socket_for(family).fd.valid())
      return Error{configured.to_string() + ": " + impl->socket_for(family).unavailable};
    impl->destinations.push_back({configured, std::nullopt, 0, false});
    impl->stats.push_back({configured.to_string(), "", 0, 0, ""});
    impl->error_logs.emplace_back();
  }
  // Names are looked up once here, so the first datagrams already reach them; a failure is retried
  // in the background.
  for (std::size_t i = 0; i < impl->destinations.size(); ++i) {
    impl->apply(i, o.resolver(impl->destinations[i].configured.endpoint));
    if (!impl->destinations[i].address)
      impl->destinations[i].next_resolve_ns =
          monotonic_ns() + std::chrono::nanoseconds(o.resolve_retry_interval).count();
  }
  return std::unique_ptr<UdpSender>(new UdpSender(std::move(impl)));
}

UdpSender::UdpSender(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
UdpSender::~UdpSender() = default;

std::size_t UdpSender::send(std::string_view datagram) {
  impl_->collect_answers();
  impl_->collect_errors();
  std::size_t accepted = 0;
  for (std::size_t i = 0; i < impl_->destinations.size(); ++i)
    if (impl_->send_to(i, datagram)) ++accepted;
  impl_->collect_errors();
  return accepted;
}

void UdpSender::collect_errors() {
  impl_->collect_answers();
  impl_->collect_errors();
}

std::span<const DestinationStats> UdpSender::stats() const {
  return impl_->stats;
}
std::uint64_t UdpSender::total_errors() const {
  return impl_->total_errors;
}

}  // namespace ugvwatch::output
