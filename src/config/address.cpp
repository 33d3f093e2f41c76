#include "ugvwatch/config/address.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>

namespace ugvwatch::config {
namespace {

Error problem(std::string message) {
  return Error{"", "", std::move(message)};
}

std::string quoted(std::string_view text) {
  return "\"" + std::string(text) + "\"";
}

bool is_digits(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// RFC 1123 host name: dot-separated labels of letters, digits and '-', not starting or ending with '-'.
bool is_host_name(std::string_view name) {
  if (name.empty() || name.size() > 253) return false;
  std::size_t label_start = 0;
  while (label_start <= name.size()) {
    const auto dot = name.find('.', label_start);
    const auto label =
        name.substr(label_start, dot == std::string_view::npos ? std::string_view::npos : dot - label_start);
    if (label.empty() || label.size() > 63 || label.front() == '-' || label.back() == '-') return false;
    for (const char c : label)
      if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '-') return false;
    if (dot == std::string_view::npos) break;
    label_start = dot + 1;
  }
  return true;
}

bool is_zone_id(std::string_view zone) {
  return !zone.empty() && zone.size() < 16 && std::all_of(zone.begin(), zone.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.' || c == '-';
  });
}

// `text` is the whole address as written, for the messages; `rest` is "HOST:PORT" within it.
Result<HostPort> parse_host_port(std::string_view text, std::string_view rest, std::string_view expected) {
  HostPort result;
  std::string_view port_text;
  if (rest.starts_with('[')) {
    const auto close = rest.find(']');
    if (close == std::string_view::npos)
      return std::vector{
          problem(quoted(text) + " has an unclosed '[' (expected " + std::string(expected) + ")")};
    const auto host = rest.substr(1, close - 1);
    const auto percent = host.find('%');
    const std::string address(host.substr(0, percent));
    std::array<unsigned char, 16> bytes{};
    if (inet_pton(AF_INET6, address.c_str(), bytes.data()) != 1)
      return std::vector{problem(quoted(host) + " is not a valid IPv6 address")};
    if (percent != std::string_view::npos && !is_zone_id(host.substr(percent + 1)))
      return std::vector{problem(quoted(host) + " has an invalid zone (interface) after '%'")};
    if (std::all_of(bytes.begin(), bytes.end(), [](unsigned char b) { return b == 0; }))
      return std::vector{problem(quoted(text) + ": the unspecified address [::] cannot be connected to")};
    if (rest.size() == close + 1 || rest[close + 1] != ':')
      return std::vector{problem(quoted(text) + " has no port (expected " + std::string(expected) + ")")};
    result.host = std::string(host);
    result.kind = HostKind::ipv6;
    port_text = rest.substr(close + 2);
  } else {
    const auto colon = rest.rfind(':');
    if (colon == std::string_view::npos)
      return std::vector{problem(quoted(text) + " has no port (expected " + std::string(expected) + ")")};
    if (rest.find(':') != colon)
      return std::vector{
          problem(quoted(text) + ": an IPv6 address must be written in brackets, e.g. [::1]:5600")};
    const auto host = rest.substr(0, colon);
    if (host.empty())
      return std::vector{problem(quoted(text) + " has no host (expected " + std::string(expected) + ")")};
    const bool looks_numeric =
        std::all_of(host.begin(), host.end(), [](char c) { return (c >= '0' && c <= '9') || c == '.'; });
    if (looks_numeric) {
      const std::string address(host);
      std::array<unsigned char, 4> bytes{};
      if (inet_pton(AF_INET, address.c_str(), bytes.data()) != 1)
        return std::vector{problem(quoted(host) + " is not a valid IPv4 address")};
      if (bytes == std::array<unsigned char, 4>{0, 0, 0, 0})
        return std::vector{
            problem(quoted(text) + ": the unspecified address 0.0.0.0 cannot be connected to")};
      result.kind = HostKind::ipv4;
    } else {
      if (!is_host_name(host)) return std::vector{problem(quoted(host) + " is not a valid host name")};
      result.kind = HostKind::name;
    }
    result.host = std::string(host);
    port_text = rest.substr(colon + 1);
  }
  unsigned port = 0;
  const auto* end = port_text.data() + port_text.size();
  const auto parsed = std::from_chars(port_text.data(), end, port);
  if (!is_digits(port_text) || parsed.ptr != end || port_text.size() > 5 || port == 0 || port > 65535)
    return std::vector{
        problem(quoted(text) + ": port " + quoted(port_text) + " is not a number from 1 to 65535")};
  result.port = static_cast<std::uint16_t>(port);
  return result;
}

}  // namespace

std::string HostPort::to_string() const {
  const auto port_text = std::to_string(port);
  if (kind == HostKind::ipv6) return "[" + host + "]:" + port_text;
  return host + ":" + port_text;
}

Result<LaserAddress> parse_laser_address(std::string_view text) {
  constexpr std::string_view scheme = "tcp://";
  constexpr std::string_view serial_scheme = "serial://";
  constexpr std::string_view expected = "tcp://HOST:PORT";
  constexpr std::string_view either = "tcp://HOST:PORT or serial:///dev/DEVICE";
  if (text.starts_with(serial_scheme)) {
    const auto path = text.substr(serial_scheme.size());
    if (path.empty())
      return std::vector{problem(quoted(text) + " has no device path (expected serial:///dev/DEVICE)")};
    if (!path.starts_with('/'))
      return std::vector{problem(quoted(text) + ": the device path must be absolute, e.g. serial:///dev/ttyACM0")};
    if (path.back() == '/')
      return std::vector{problem(quoted(text) + ": the device path names a directory, not a device")};
    for (const char c : path)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        return std::vector{problem(quoted(text) + ": the device path has a control character")};
    LaserAddress address;
    address.transport = LaserTransport::serial;
    address.device = std::string(path);
    return address;
  }
  if (!text.starts_with(scheme)) {
    const auto separator = text.find("://");
    if (separator != std::string_view::npos)
      return std::vector{problem(quoted(text) + ": unsupported scheme " + quoted(text.substr(0, separator)) +
                                 " (expected " + std::string(either) + ")")};
    if (text.starts_with("/dev/"))
      return std::vector{problem(quoted(text) + ": a serial device is written serial://" + std::string(text))};
    return std::vector{problem(quoted(text) + " does not start with \"tcp://\" or \"serial://\" (expected " +
                               std::string(either) + ")")};
  }
  auto endpoint = parse_host_port(text, text.substr(scheme.size()), expected);
  if (!endpoint) return endpoint.errors();
  LaserAddress address;
  address.endpoint = std::move(endpoint).value();
  return address;
}

Result<UdpDestination> parse_udp_destination(std::string_view text) {
  auto endpoint = parse_host_port(text, text, "HOST:PORT");
  if (!endpoint) return endpoint.errors();
  UdpDestination destination{std::move(endpoint).value(), Delivery::unicast};
  const auto& host = destination.endpoint.host;
  if (destination.endpoint.kind == HostKind::ipv4) {
    std::array<unsigned char, 4> bytes{};
    inet_pton(AF_INET, host.c_str(), bytes.data());
    if (bytes[0] >= 224 && bytes[0] <= 239) destination.delivery = Delivery::multicast;
    if (bytes == std::array<unsigned char, 4>{255, 255, 255, 255}) destination.delivery = Delivery::broadcast;
  } else if (destination.endpoint.kind == HostKind::ipv6) {
    std::array<unsigned char, 16> bytes{};
    inet_pton(AF_INET6, host.substr(0, host.find('%')).c_str(), bytes.data());
    if (bytes[0] == 0xff) destination.delivery = Delivery::multicast;
  }
  return destination;
}

Result<BrokerAddress> parse_broker_url(std::string_view text) {
  constexpr std::string_view plain = "mqtt://";
  constexpr std::string_view tls = "mqtts://";
  constexpr std::string_view expected = "mqtt://HOST:PORT or mqtts://HOST:PORT";
  BrokerAddress address;
  std::string_view rest;
  if (text.starts_with(plain)) {
    rest = text.substr(plain.size());
  } else if (text.starts_with(tls)) {
    rest = text.substr(tls.size());
    address.tls = true;
  } else {
    const auto separator = text.find("://");
    if (separator != std::string_view::npos)
      return std::vector{problem(quoted(text) + ": unsupported scheme " + quoted(text.substr(0, separator)) +
                                 " (expected " + std::string(expected) + ")")};
    return std::vector{problem(quoted(text) + " does not start with \"mqtt://\" or \"mqtts://\" (expected " +
                               std::string(expected) + ")")};
  }
  if (rest.find('/') != std::string_view::npos)
    return std::vector{problem(quoted(text) + ": a broker URL has no path (expected " + std::string(expected) + ")")};
  auto endpoint = parse_host_port(text, rest, expected);
  if (!endpoint) return endpoint.errors();
  address.endpoint = std::move(endpoint).value();
  return address;
}

bool is_loopback(const HostPort& endpoint) {
  if (endpoint.kind == HostKind::ipv4) return endpoint.host.starts_with("127.");
  if (endpoint.kind != HostKind::ipv6) return false;
  in6_addr address{};
  return inet_pton(AF_INET6, endpoint.host.c_str(), &address) == 1 && IN6_IS_ADDR_LOOPBACK(&address);
}

}  // namespace ugvwatch::config
