// A minimal HTTP and WebSocket client on Boost.Beast for the view's tests: blocking calls, each
// bounded by a receive timeout on the socket, so that no test can hang on the server.
#pragma once

#include <sys/socket.h>
#include <sys/time.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <optional>
#include <string>

namespace ugvwatch::testing {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

inline void set_receive_timeout(tcp::socket& socket, std::chrono::milliseconds timeout) {
  timeval tv{};
  tv.tv_sec = static_cast<time_t>(timeout.count() / 1000);
  tv.tv_usec = static_cast<suseconds_t>((timeout.count() % 1000) * 1000);
  setsockopt(socket.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  setsockopt(socket.native_handle(), SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
}

inline tcp::socket connect_to(asio::io_context& io, std::uint16_t port, std::chrono::milliseconds timeout) {
  tcp::socket socket(io);
  socket.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  set_receive_timeout(socket, timeout);
  return socket;
}

// One request on a fresh connection; the response, or nullopt if none came.
inline std::optional<http::response<http::string_body>> http_request(std::uint16_t port, http::verb method,
                                                                     const std::string& target) {
  asio::io_context io;
  auto socket = connect_to(io, port, std::chrono::seconds(5));
  http::request<http::empty_body> req{method, target, 11};
  req.set(http::field::host, "127.0.0.1");
  req.keep_alive(false);
  beast::error_code ec;
  http::write(socket, req, ec);
  if (ec) return std::nullopt;
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.skip(method == http::verb::head);  // a HEAD response has a length but no body
  http::read(socket, buffer, parser, ec);
  if (ec && ec != http::error::end_of_stream) return std::nullopt;
  return parser.release();
}

// Raw bytes in, whatever the server answers before it closes (up to 64 kB) out.
inline std::string raw_exchange(std::uint16_t port, const std::string& bytes) {
  asio::io_context io;
  auto socket = connect_to(io, port, std::chrono::seconds(5));
  beast::error_code ec;
  asio::write(socket, asio::buffer(bytes), ec);
  std::string answer;
  char chunk[4096];
  while (answer.size() < 65536) {
    const auto n = socket.read_some(asio::buffer(chunk), ec);
    if (ec) break;
    answer.append(chunk, n);
  }
  return answer;
}

// A WebSocket upgrade request for `target`, raw: the server's answer, when it declines, as text.
inline std::string raw_upgrade(std::uint16_t port, const std::string& target) {
  return raw_exchange(port, "GET " + target +
                                " HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                                "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n");
}

class WsClient {
 public:
  // Connects and does the handshake (see open()).
  WsClient(std::uint16_t port, const std::string& target = "/ws",
           std::chrono::milliseconds timeout = std::chrono::seconds(10))
      : ws_(connect_to(io_, port, timeout)) {
    ws_.handshake("127.0.0.1:" + std::to_string(port), target, ec_);
  }

  [[nodiscard]] bool open() const { return !ec_ && ws_.is_open(); }

  // The next text message, or nullopt on a timeout or a closed connection.
  std::optional<std::string> read() {
    beast::flat_buffer buffer;
    ws_.read(buffer, ec_);
    if (ec_) return std::nullopt;
    return beast::buffers_to_string(buffer.data());
  }

  bool write(const std::string& text) {
    ws_.text(true);
    ws_.write(asio::buffer(text), ec_);
    return !ec_;
  }

 private:
  asio::io_context io_;
  websocket::stream<tcp::socket> ws_;
  beast::error_code ec_;
};

}  // namespace ugvwatch::testing
