// Boost.Beast stays in this file: its headers are heavy, and nothing else needs them.
#include "ugvwatch/view/view_server.hpp"

#include <array>
#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "page_assets.hpp"
#include "ugvwatch/common/logging.hpp"

namespace ugvwatch::view {

namespace {
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

constexpr auto kRequestTimeout = std::chrono::seconds(10);  // a client that sends no request goes
constexpr std::uint32_t kHeaderLimit = 8 * 1024;
constexpr std::uint64_t kBodyLimit = 1024;  // the page sends GETs: nothing needs a body

using Message = std::shared_ptr<const std::string>;

// Runs a handler's body so that no exception reaches the I/O thread's loop.
template <typename Body>
void guarded(std::string_view what, Body&& body) noexcept {
  try {
    body();
  } catch (const std::exception& e) {
    spdlog::warn("view: {}: {}", what, e.what());
  } catch (...) {
    spdlog::warn("view: {}: unknown exception", what);
  }
}
}  // namespace

class WsSession;

struct ViewServer::Impl {
  ViewServerOptions options;
  ControlHandler on_control;
  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  tcp::endpoint bound;
  std::thread thread;
  std::atomic<bool> stopped{false};

  mutable std::mutex mutex;
  std::vector<std::weak_ptr<WsSession>> sessions;  // guarded by mutex
  std::array<Message, 2> latest;                   // guarded by mutex; by MessageKind

  std::atomic<std::uint64_t> messages_dropped{0};
  std::atomic<std::uint64_t> bad_requests{0};
  std::atomic<std::uint64_t> refused_clients{0};

  void accept();
  // Live sessions; drops the ones that ended. Caller holds `mutex`.
  std::size_t prune_sessions();
};

// One page's WebSocket. Messages wait in a bounded queue; one write at a time is in flight.
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(ViewServer::Impl& server, tcp::socket socket) : server_(server), ws_(std::move(socket)) {}

  void start(http::request<http::string_body> request) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(server_.options.max_control_bytes);
    ws_.auto_fragment(false);  // one frame per message: nothing gains from splitting on the loopback
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      {
        std::lock_guard lock(self->mutex_);
        self->accepted_ = true;
      }
      self->read();
      self->kick();
    });
  }

  // Any thread. Returns whether the oldest message had to go.
  bool enqueue(Message message) {
    bool dropped = false;
    bool post = false;
    {
      std::lock_guard lock(mutex_);
      if (closed_) return false;
      queue_.push_back(std::move(message));
      if (queue_.size() > server_.options.queue_depth) {
        queue_.pop_front();
        dropped = true;
      }
      post = !kick_pending_;
      kick_pending_ = true;
    }
    if (post) asio::post(ws_.get_executor(), [self = shared_from_this()] { self->write_next(); });
    return dropped;
  }

  // On the I/O thread: closes the connection.
  void close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
      queue_.clear();
    }
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
    beast::get_lowest_layer(ws_).socket().close(ignored);
  }

 private:
  void kick() {
    {
      std::lock_guard lock(mutex_);
      kick_pending_ = true;
    }
    write_next();
  }

  void write_next() {
    {
      std::lock_guard lock(mutex_);
      kick_pending_ = false;
      if (!accepted_ || writing_ || closed_ || queue_.empty() || !ws_.is_open()) return;
      current_ = std::move(queue_.front());
      queue_.pop_front();
      writing_ = true;
    }
    ws_.text(true);
    ws_.async_write(asio::buffer(*current_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      {
        std::lock_guard lock(self->mutex_);
        self->writing_ = false;
        self->current_.reset();
      }
      if (ec) {
        self->close();
        return;
      }
      self->write_next();
    });
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        // The page went, or sent more than a control may be: the connection ends.
        self->close();
        return;
      }
      if (self->ws_.got_text() && self->server_.on_control) {
        const auto data = self->buffer_.data();
        const std::string text(static_cast<const char*>(data.data()), data.size());
        guarded("control message", [&] { self->server_.on_control(text); });
      }
      self->buffer_.consume(self->buffer_.size());
      self->read();
    });
  }

  ViewServer::Impl& server_;
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  std::mutex mutex_;
  std::deque<Message> queue_;  // guarded by mutex_
  Message current_;            // the message being written; guarded by mutex_
  bool writing_ = false;       // guarded by mutex_
  bool kick_pending_ = false;  // guarded by mutex_: a write_next() is posted
  bool closed_ = false;        // guarded by mutex_
  bool accepted_ = false;      // guarded by mutex_: the handshake is done, writes may start
};

namespace {

// One HTTP connection: requests answered in turn until the client closes, sends something that
// is not HTTP, or asks for the WebSocket (then the connection becomes a WsSession).
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(ViewServer::Impl& server, tcp::socket socket) : server_(server), stream_(std::move(socket)) {}

  void read() {
    parser_.emplace();
    parser_->header_limit(kHeaderLimit);
    parser_->body_limit(kBodyLimit);
    stream_.expires_after(kRequestTimeout);
    http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      guarded("HTTP request", [&] { self->on_read(ec); });
    });
  }

 private:
  void on_read(beast::error_code ec) {
    if (ec == http::error::end_of_stream || ec == beast::error::timeout || ec == asio::error::operation_aborted ||
        ec == asio::error::connection_reset || ec == asio::error::eof) {
      close();
      return;
    }
    if (ec) {
      // Not HTTP, or over the limits: said so, and the connection ends.
      respond(error_response(http::status::bad_request, "bad request: " + ec.message() + "\n", 11), false);
      return;
    }
    auto request = parser_->release();
    const std::string_view target(request.target().data(), request.target().size());
    const auto path = target.substr(0, target.find('?'));

    if (websocket::is_upgrade(request)) {
      if (path != "/ws") {
        respond(error_response(http::status::not_found, "not found\n", request.version()), false);
        return;
      }
      std::size_t clients = 0;
      {
        std::lock_guard lock(server_.mutex);
        clients = server_.prune_sessions();
      }
      if (clients >= server_.options.max_clients) {
        ++server_.refused_clients;  // not the client's fault: not counted as a bad request
        respond(error_response(http::status::service_unavailable, "too many viewers\n", request.version(), false),
                false);
        return;
      }
      stream_.expires_never();
      auto session = std::make_shared<WsSession>(server_, stream_.release_socket());
      {
        std::lock_guard lock(server_.mutex);
        server_.sessions.push_back(session);
        // What a late page must see first: the latest of each kind.
        for (const auto& m : server_.latest) {
          if (m) session->enqueue(m);
        }
      }
      session->start(std::move(request));
      return;
    }

    const bool head = request.method() == http::verb::head;
    if (request.method() != http::verb::get && !head) {
      auto res = error_response(http::status::method_not_allowed, "only GET\n", request.version());
      res.set(http::field::allow, "GET, HEAD");
      respond(std::move(res), false);
      return;
    }
    const PageAsset* asset = find_page_asset(path);
    if (asset == nullptr) {
      respond(error_response(http::status::not_found, "not found\n", request.version()), request.keep_alive());
      return;
    }
    http::response<http::string_body> res{http::status::ok, request.version()};
    res.set(http::field::content_type, std::string(asset->content_type));
    res.set(http::field::cache_control, "no-store");
    res.set(http::field::server, "ugvwatch view");
    if (head) {
      res.content_length(asset->body.size());
    } else {
      res.body() = std::string(asset->body);
      res.prepare_payload();
    }
    res.keep_alive(request.keep_alive());
    respond(std::move(res), request.keep_alive());
  }

  http::response<http::string_body> error_response(http::status status, std::string body, unsigned version,
                                                   bool bad_request = true) {
    if (bad_request) ++server_.bad_requests;
    http::response<http::string_body> res{status, version};
    res.set(http::field::content_type, "text/plain; charset=utf-8");
    res.set(http::field::server, "ugvwatch view");
    res.body() = std::move(body);
    res.prepare_payload();
    return res;
  }

  void respond(http::response<http::string_body> res, bool keep_alive) {
    res.keep_alive(keep_alive);
    auto owned = std::make_shared<http::response<http::string_body>>(std::move(res));
    stream_.expires_after(kRequestTimeout);
    http::async_write(stream_, *owned,
                      [self = shared_from_this(), owned, keep_alive](beast::error_code ec, std::size_t) {
                        guarded("HTTP response", [&] {
                          if (ec || !keep_alive) {
                            self->close();
                            return;
                          }
                          self->read();
                        });
                      });
  }

  void close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    stream_.socket().close(ignored);
  }

  ViewServer::Impl& server_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

tcp::endpoint endpoint_of(const ViewServerOptions& options) {
  beast::error_code ec;
  const auto address = asio::ip::make_address(options.address, ec);
  if (ec) throw std::runtime_error("view: '" + options.address + "' is not a numeric IP address");
  return {address, options.port};
}

}  // namespace

std::size_t ViewServer::Impl::prune_sessions() {
  std::erase_if(sessions, [](const std::weak_ptr<WsSession>& s) { return s.expired(); });
  return sessions.size();
}

void ViewServer::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted || !acceptor.is_open()) return;
    if (!ec) {
      guarded("connection", [&] { std::make_shared<HttpSession>(*this, std::move(socket))->read(); });
    } else {
      spdlog::warn("view: accept: {}", ec.message());
    }
    accept();
  });
}

ViewServer::ViewServer(ViewServerOptions options, ControlHandler on_control) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  impl_->on_control = std::move(on_control);
  const auto endpoint = endpoint_of(impl_->options);
  beast::error_code ec;
  auto& acceptor = impl_->acceptor;
  acceptor.open(endpoint.protocol(), ec);
  if (!ec) acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor.bind(endpoint, ec);
  if (!ec) acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (!ec) impl_->bound = acceptor.local_endpoint(ec);
  if (ec) {
    throw std::runtime_error("view: cannot listen on " + impl_->options.address + ":" +
                             std::to_string(impl_->options.port) + ": " + ec.message());
  }
  impl_->accept();
  impl_->thread = std::thread([impl = impl_.get()] {
    // Handlers are guarded one by one; this catches whatever the loop itself might throw.
    for (;;) {
      try {
        impl->io.run();
        return;
      } catch (const std::exception& e) {
        spdlog::error("view: server thread: {}", e.what());
      } catch (...) {
        spdlog::error("view: server thread: unknown exception");
      }
    }
  });
}

ViewServer::~ViewServer() { stop(); }

void ViewServer::stop() {
  if (impl_->stopped.exchange(true)) return;
  asio::post(impl_->io, [impl = impl_.get()] {
    beast::error_code ignored;
    impl->acceptor.close(ignored);
    std::vector<std::shared_ptr<WsSession>> live;
    {
      std::lock_guard lock(impl->mutex);
      for (const auto& w : impl->sessions) {
        if (auto s = w.lock()) live.push_back(std::move(s));
      }
      impl->sessions.clear();
    }
    for (const auto& s : live) s->close();
    // HTTP connections still open would keep the loop for their timeout: it ends here instead.
    impl->io.stop();
  });
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::uint16_t ViewServer::port() const { return impl_->bound.port(); }

std::string ViewServer::url() const {
  const auto address = impl_->bound.address();
  const auto host = address.is_v6() ? "[" + address.to_string() + "]" : address.to_string();
  return "http://" + host + ":" + std::to_string(port()) + "/";
}

void ViewServer::publish(MessageKind kind, std::string message) {
  auto shared = std::make_shared<const std::string>(std::move(message));
  std::vector<std::shared_ptr<WsSession>> live;
  {
    std::lock_guard lock(impl_->mutex);
    impl_->latest[static_cast<std::size_t>(kind)] = shared;
    for (const auto& w : impl_->sessions) {
      if (auto s = w.lock()) live.push_back(std::move(s));
    }
  }
  // Outside the server's lock: a session's enqueue takes its own.
  for (const auto& s : live) {
    if (s->enqueue(shared)) ++impl_->messages_dropped;
  }
}

ViewServerStats ViewServer::stats() const {
  ViewServerStats s;
  {
    std::lock_guard lock(impl_->mutex);
    s.clients = impl_->prune_sessions();
  }
  s.messages_dropped = impl_->messages_dropped.load();
  s.bad_requests = impl_->bad_requests.load();
  s.refused_clients = impl_->refused_clients.load();
  return s;
}

}  // namespace ugvwatch::view
