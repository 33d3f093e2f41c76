// The view's HTTP + WebSocket server without a browser: the page, bad requests, the stream of
// messages, the bounds on clients and queues, and controls from the page.
#include <catch2/catch.hpp>
#include <future>

#include "ugvwatch/view/view_server.hpp"
#include "web_client.hpp"

namespace {
using ugvwatch::view::MessageKind;
using ugvwatch::view::ViewServer;
using ugvwatch::view::ViewServerOptions;
namespace t = ugvwatch::testing;
namespace http = t::http;

ViewServerOptions loopback() {
  ViewServerOptions o;
  o.address = "127.0.0.1";
  o.port = 0;
  return o;
}
}  // namespace

TEST_CASE("view server serves the page, its script and its style", "[view][server]") {
  ViewServer server(loopback(), {});
  REQUIRE(server.port() != 0);
  CHECK(server.url() == "http://127.0.0.1:" + std::to_string(server.port()) + "/");

  const auto page = t::http_request(server.port(), http::verb::get, "/");
  REQUIRE(page);
  CHECK(page->result() == http::status::ok);
  CHECK(std::string(page->at(http::field::content_type)).starts_with("text/html"));
  // The contract's state attributes are on <body> from the start.
  CHECK(page->body().find(R"(<body data-points="0" data-humans="0" data-seq="" data-windows="0">)") !=
        std::string::npos);

  const auto script = t::http_request(server.port(), http::verb::get, "/view.js?v=1");
  REQUIRE(script);
  CHECK(script->result() == http::status::ok);
  CHECK(std::string(script->at(http::field::content_type)).starts_with("text/javascript"));
  CHECK(script->body().find("new WebSocket") != std::string::npos);

  const auto style = t::http_request(server.port(), http::verb::get, "/view.css");
  REQUIRE(style);
  CHECK(style->result() == http::status::ok);

  const auto head = t::http_request(server.port(), http::verb::head, "/");
  REQUIRE(head);
  CHECK(head->result() == http::status::ok);
  CHECK(std::stoul(std::string(head->at(http::field::content_length))) == page->body().size());
  CHECK(server.stats().bad_requests == 0);
}

TEST_CASE("view server answers bad requests with 400, 404 and 405 and goes on serving", "[view][server]") {
  ViewServer server(loopback(), {});

  const auto missing = t::http_request(server.port(), http::verb::get, "/no/such/file");
  REQUIRE(missing);
  CHECK(missing->result() == http::status::not_found);

  const auto post = t::http_request(server.port(), http::verb::post, "/");
  REQUIRE(post);
  CHECK(post->result() == http::status::method_not_allowed);

  const auto garbage = t::raw_exchange(server.port(), std::string("\x16\x03\x01 not http at all\r\n\r\n"));
  CHECK(garbage.starts_with("HTTP/1.1 400"));

  const auto huge = t::raw_exchange(server.port(), "GET / HTTP/1.1\r\nX: " + std::string(20000, 'a') + "\r\n\r\n");
  CHECK(huge.starts_with("HTTP/1.1 400"));

  // A WebSocket upgrade anywhere but /ws is not found either.
  CHECK(t::raw_upgrade(server.port(), "/socket").starts_with("HTTP/1.1 404"));

  CHECK(server.stats().bad_requests == 5);
  const auto page = t::http_request(server.port(), http::verb::get, "/");
  REQUIRE(page);
  CHECK(page->result() == http::status::ok);
}

TEST_CASE("view server streams messages in order and gives a late page the latest of each kind", "[view][server]") {
  ViewServer server(loopback(), {});
  t::WsClient first(server.port());
  REQUIRE(first.open());
  // The session is registered before the handshake's answer: what is published now reaches it.
  server.publish(MessageKind::image, R"({"type":"image","n":0})");
  for (int i = 1; i <= 3; ++i) server.publish(MessageKind::cycle, R"({"type":"cycle","n":)" + std::to_string(i) + "}");
  CHECK(first.read() == R"({"type":"image","n":0})");
  for (int i = 1; i <= 3; ++i) CHECK(first.read() == R"({"type":"cycle","n":)" + std::to_string(i) + "}");

  t::WsClient late(server.port());
  REQUIRE(late.open());
  CHECK(late.read() == R"({"type":"cycle","n":3})");
  CHECK(late.read() == R"({"type":"image","n":0})");
  CHECK(server.stats().clients == 2);
}

TEST_CASE("view server drops a slow page's oldest messages and never blocks the publisher", "[view][server]") {
  auto options = loopback();
  options.queue_depth = 4;
  ViewServer server(options, {});
  t::WsClient slow(server.port());
  REQUIRE(slow.open());
  // Far more than the socket buffers hold, while the client reads nothing.
  const std::string padding(64 * 1024, 'x');
  constexpr int kMessages = 400;
  for (int i = 0; i < kMessages; ++i) {
    server.publish(MessageKind::cycle, R"({"n":)" + std::to_string(i) + R"(,"pad":")" + padding + "\"}");
  }
  CHECK(server.stats().messages_dropped > 0);
  // What arrives is in order, and ends with the newest message.
  int last = -1;
  while (last != kMessages - 1) {
    const auto m = slow.read();
    REQUIRE(m);
    const auto n = std::stoi(m->substr(5, m->find(',') - 5));
    CHECK(n > last);
    last = n;
  }
}

TEST_CASE("view server refuses clients over its limit with 503", "[view][server]") {
  auto options = loopback();
  options.max_clients = 1;
  ViewServer server(options, {});
  t::WsClient one(server.port());
  REQUIRE(one.open());
  CHECK(t::raw_upgrade(server.port(), "/ws").starts_with("HTTP/1.1 503"));
  t::WsClient two(server.port());
  CHECK_FALSE(two.open());
  CHECK(server.stats().refused_clients == 2);
  CHECK(server.stats().bad_requests == 0);
}

TEST_CASE("view server hands the page's controls to its handler and stops with pages connected", "[view][server]") {
  std::promise<std::string> received;
  auto control = received.get_future();
  auto server = std::make_unique<ViewServer>(loopback(), [&](std::string_view text) {
    if (text == "throw") throw std::runtime_error("a handler that fails");
    received.set_value(std::string(text));
  });
  t::WsClient page(server->port());
  REQUIRE(page.open());
  REQUIRE(page.write("throw"));  // logged; the connection goes on
  REQUIRE(page.write("pause"));
  REQUIRE(control.wait_for(std::chrono::seconds(5)) == std::future_status::ready);
  CHECK(control.get() == "pause");

  // An over-long control ends that connection only.
  t::WsClient other(server->port());
  REQUIRE(other.open());
  other.write(std::string(4096, 'a'));
  CHECK_FALSE(other.read());

  const auto before = std::chrono::steady_clock::now();
  server->stop();
  CHECK_FALSE(page.read());
  // Closed by the stop, not by the read's timeout of 10 s.
  CHECK(std::chrono::steady_clock::now() - before < std::chrono::seconds(5));
  server.reset();
}

TEST_CASE("view server reports an address it cannot listen on", "[view][server]") {
  ViewServer taken(loopback(), {});
  auto same = loopback();
  same.port = taken.port();
  CHECK_THROWS_WITH(ViewServer(same, {}), Catch::Contains("cannot listen on 127.0.0.1:" + std::to_string(taken.port())));
  auto bad = loopback();
  bad.address = "localhost";
  CHECK_THROWS_WITH(ViewServer(bad, {}), Catch::Contains("not a numeric IP address"));
}
