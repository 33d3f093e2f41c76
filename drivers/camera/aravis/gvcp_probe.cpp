#include "gvcp_probe.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "ugvwatch/common/clock.hpp"

namespace ugvwatch::camera {

namespace {

constexpr std::uint16_t kGvcpPort = 3956;
constexpr std::uint8_t kGvcpKey = 0x42;
constexpr std::uint8_t kFlagAcknowledge = 0x01;
constexpr std::uint16_t kDiscoveryCommand = 0x0002;
constexpr std::uint16_t kDiscoveryAck = 0x0003;
constexpr std::uint16_t kRequestId = 0x7557;

class Socket {
 public:
  Socket() : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0)) {}
  ~Socket() {
    if (fd_ >= 0) ::close(fd_);
  }
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  [[nodiscard]] int fd() const { return fd_; }

 private:
  int fd_;
};

std::uint16_t read_be16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] << 8 | p[1]);
}

}  // namespace

bool is_ipv4_address(const std::string& address) {
  in_addr parsed{};
  return ::inet_pton(AF_INET, address.c_str(), &parsed) == 1;
}

Status probe_gvcp(const std::string& address, std::chrono::milliseconds timeout,
                  const std::atomic<bool>& stop_requested) {
  sockaddr_in peer{};
  peer.sin_family = AF_INET;
  peer.sin_port = htons(kGvcpPort);
  if (::inet_pton(AF_INET, address.c_str(), &peer.sin_addr) != 1) {
    return error_message(fmt::format("'{}' is not an IPv4 address", address));
  }
  Socket socket;
  if (socket.fd() < 0)
    return error_message(fmt::format("cannot open a UDP socket: {}", std::strerror(errno)));

  const std::array<std::uint8_t, 8> command{kGvcpKey,        kFlagAcknowledge, 0, kDiscoveryCommand, 0, 0,
                                            kRequestId >> 8, kRequestId & 0xff};
  // Connected, so that an ICMP "port unreachable" comes back as ECONNREFUSED instead of a timeout.
  if (::connect(socket.fd(), reinterpret_cast<const sockaddr*>(&peer), sizeof peer) < 0 ||
      ::send(socket.fd(), command.data(), command.size(), 0) < 0) {
    return error_message(fmt::format("cannot send a GigE Vision discovery to {}:{}: {}", address, kGvcpPort,
                                     std::strerror(errno)));
  }
  const std::int64_t deadline = monotonic_ns() + std::chrono::nanoseconds(timeout).count();
  std::array<std::uint8_t, 576> reply{};
  for (;;) {
    const std::int64_t left_ms = (deadline - monotonic_ns()) / 1'000'000;
    if (left_ms <= 0 || stop_requested) break;
    pollfd p{socket.fd(), POLLIN, 0};
    // Short slices, so that stop() is noticed quickly.
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<std::int64_t>(left_ms, 50)));
    if (ready <= 0) continue;
    const ssize_t n = ::recv(socket.fd(), reply.data(), reply.size(), 0);
    if (n < 0 && errno == ECONNREFUSED) {
      return error_message(fmt::format("nothing listens on {}:{}", address, kGvcpPort));
    }
    if (n >= 8 && read_be16(reply.data() + 2) == kDiscoveryAck && read_be16(reply.data() + 6) == kRequestId) {
      return {};
    }
  }
  return error_message(fmt::format("no GigE Vision discovery reply from {}:{} within {} ms", address,
                                   kGvcpPort, timeout.count()));
}

}  // namespace ugvwatch::camera
