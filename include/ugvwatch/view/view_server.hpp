// The HTTP + WebSocket server of `ugvwatch view` (docs/view.md): serves the page compiled into the
// binary and pushes JSON messages to every connected page over a WebSocket at /ws.
//
// One I/O thread of its own does all the networking. publish() may be called from any thread and
// never blocks on a client: each client has a queue of its own, bounded, and when a slow client's
// queue is full its oldest message goes (counted), so a page that cannot keep up sees the newest
// state, and the producer never waits. The number of clients is bounded too (the next one is
// answered 503). The latest message of each kind is kept and sent first to a page that connects
// later, so that a page opened after the last cycle still shows it. Requests that are not HTTP, too
// large, or for another method are answered 400 / 405, unknown paths 404; none ends the server.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace ugvwatch::view {

struct ViewServerOptions {
  std::string address = "127.0.0.1";  // numeric IPv4 or IPv6 address
  std::uint16_t port = 0;              // 0: a free port chosen by the kernel (see port())
  std::size_t max_clients = 8;         // WebSocket clients at once; the next is answered 503
  std::size_t queue_depth = 64;        // messages waiting per client; the oldest goes when full
  std::size_t max_control_bytes = 1024;  // a longer message from a page closes its connection
};

// The kinds of message publish() takes; the latest of each is replayed to a page that connects.
enum class MessageKind { cycle, image };

struct ViewServerStats {
  std::size_t clients = 0;             // WebSocket clients connected now
  std::uint64_t messages_dropped = 0;  // oldest messages dropped from full client queues
  std::uint64_t bad_requests = 0;      // answered 400, 404 or 405
  std::uint64_t refused_clients = 0;   // answered 503: max_clients reached
};

class ViewServer {
 public:
  // A text message from a page (a control, docs/view.md); called on the server's thread. An
  // exception out of it is logged, and the connection goes on.
  using ControlHandler = std::function<void(std::string_view message)>;

  // Binds, listens and starts the server's thread. Throws std::runtime_error naming the address
  // when it cannot (a bad address, a port in use).
  ViewServer(ViewServerOptions options, ControlHandler on_control);
  ~ViewServer();  // stop()
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  [[nodiscard]] std::uint16_t port() const;
  // "http://HOST:PORT/" of the bound socket (an IPv6 host in brackets).
  [[nodiscard]] std::string url() const;

  // Queues `message` for every connected page and keeps it as the latest of its kind. Any thread.
  void publish(MessageKind kind, std::string message);

  [[nodiscard]] ViewServerStats stats() const;

  // Closes every connection and joins the thread; idempotent.
  void stop();

  // The server's state; defined, and used, in its source file only (its connections reach it).
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace ugvwatch::view
