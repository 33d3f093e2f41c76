// The MQTT client's bounded queue (docs/mqtt.md, "When the broker is away"), with a producer and a
// consumer on threads of their own as the pipeline and the sender thread use it.
#include <catch2/catch.hpp>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "ugvwatch/mqtt/outgoing_queue.hpp"

using ugvwatch::mqtt::OutgoingQueue;
using ugvwatch::mqtt::QueuedDocument;
using ugvwatch::output::DocumentKind;
using namespace std::chrono_literals;

namespace {
std::string numbered(const char* kind, int i) { return std::string(kind) + " " + std::to_string(i); }
int number_of(const std::string& text) { return std::stoi(text.substr(text.find(' ') + 1)); }
}  // namespace

TEST_CASE("outgoing queue: full of detections, the oldest go, and heartbeats keep their own room", "[mqtt][queue]") {
  OutgoingQueue queue(8, 2);
  for (int i = 0; i < 20; ++i) queue.push(DocumentKind::detection, numbered("d", i));
  queue.push(DocumentKind::heartbeat, numbered("h", 0));
  for (int i = 20; i < 30; ++i) queue.push(DocumentKind::detection, numbered("d", i));
  CHECK(queue.size() == 9);
  const auto counters = queue.counters();
  CHECK(counters.dropped_detections == 22);
  CHECK(counters.dropped_heartbeats == 0);

  // What is left comes out in the order it went in: the heartbeat before the later detections.
  QueuedDocument out;
  std::vector<std::string> got;
  while (queue.pop(out, 0ms)) got.push_back(out.payload);
  CHECK(got == std::vector<std::string>{"h 0", "d 22", "d 23", "d 24", "d 25", "d 26", "d 27", "d 28", "d 29"});

  for (int i = 1; i < 5; ++i) queue.push(DocumentKind::heartbeat, numbered("h", i));
  CHECK(queue.counters().dropped_heartbeats == 2);
  got.clear();
  while (queue.pop(out, 0ms)) got.push_back(out.payload);
  CHECK(got == std::vector<std::string>{"h 3", "h 4"});
}

TEST_CASE("outgoing queue: a producer that never waits and a slow consumer on their own threads", "[mqtt][queue]") {
  constexpr int kDocuments = 20000;
  OutgoingQueue queue(64, 4);
  std::atomic<bool> produced{false};
  std::vector<int> received;
  std::thread consumer([&] {
    QueuedDocument out;
    while (true) {
      if (!queue.pop(out, 20ms)) {
        if (produced) break;
        continue;
      }
      received.push_back(number_of(out.payload));
      // Slower than the producer, so that the queue overflows now and then.
      if (received.size() % 64 == 0) std::this_thread::sleep_for(1ms);
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kDocuments; ++i) queue.push(DocumentKind::detection, numbered("d", i));
  const auto push_time = std::chrono::steady_clock::now() - t0;
  produced = true;
  consumer.join();

  const auto counters = queue.counters();
  // Nothing lost without being counted, nothing twice, nothing out of order.
  CHECK(received.size() + counters.dropped_detections == static_cast<std::size_t>(kDocuments));
  CHECK(counters.dropped_detections > 0);
  CHECK(std::is_sorted(received.begin(), received.end()));
  CHECK(std::adjacent_find(received.begin(), received.end()) == received.end());
  // What is dropped is the oldest: the newest document always arrives.
  REQUIRE(!received.empty());
  CHECK(received.back() == kDocuments - 1);
  // The producer never waited for the slow consumer: 20000 pushes in far less than its naps.
  CHECK(push_time < 2s);
}

TEST_CASE("outgoing queue: close ends a consumer's wait at once", "[mqtt][queue]") {
  OutgoingQueue queue(4, 1);
  std::atomic<bool> returned{false};
  std::thread consumer([&] {
    QueuedDocument out;
    returned = !queue.pop(out, 60s);
  });
  queue.close();
  consumer.join();
  CHECK(returned);
}
