// The replay pacer of `ugvwatch view`: recorded time over speed, pause, step and stop.
#include <catch2/catch.hpp>
#include <future>

#include "ugvwatch/view/replay_pacer.hpp"

namespace {
using ugvwatch::view::ReplayPacer;
using namespace std::chrono_literals;

// wait_for() on a thread of its own; the future is ready when it returned.
std::future<void> wait_async(ReplayPacer& pacer, std::int64_t recorded_ns) {
  return std::async(std::launch::async, [&pacer, recorded_ns] { pacer.wait_for(recorded_ns); });
}
}  // namespace

TEST_CASE("replay pacer holds each cycle to its recorded time over the speed", "[view][pacer]") {
  ReplayPacer pacer(4.0);
  const auto start = std::chrono::steady_clock::now();
  pacer.wait_for(1'000'000'000);  // the first cycle starts the clock
  CHECK(std::chrono::steady_clock::now() - start < 100ms);
  pacer.wait_for(1'400'000'000);  // 400 ms recorded at 4x: 100 ms
  pacer.wait_for(1'800'000'000);  // and 100 ms more
  CHECK(std::chrono::steady_clock::now() - start >= 200ms);
}

TEST_CASE("replay pacer does not wait out a long gap, and starts afresh on an earlier stamp", "[view][pacer]") {
  ReplayPacer pacer(1.0);
  pacer.wait_for(0);
  const auto start = std::chrono::steady_clock::now();
  pacer.wait_for(60'000'000'000);  // a minute later in the recording
  pacer.wait_for(1'000'000);       // a new pass
  CHECK(std::chrono::steady_clock::now() - start < 1s);
}

TEST_CASE("replay pacer: paused, a cycle waits, step lets exactly one through, resume all", "[view][pacer]") {
  ReplayPacer pacer(100.0, true);
  CHECK(pacer.state().paused);
  auto first = wait_async(pacer, 0);
  CHECK(first.wait_for(100ms) == std::future_status::timeout);
  pacer.step();
  REQUIRE(first.wait_for(5s) == std::future_status::ready);

  auto second = wait_async(pacer, 25'000'000);
  CHECK(second.wait_for(100ms) == std::future_status::timeout);  // one step was one cycle
  pacer.resume();
  REQUIRE(second.wait_for(5s) == std::future_status::ready);
  CHECK_FALSE(pacer.state().paused);
  pacer.wait_for(50'000'000);  // playing: due within half a millisecond at 100x
}

TEST_CASE("replay pacer: stop releases a paused cycle and every later one", "[view][pacer]") {
  ReplayPacer pacer(1.0, true);
  auto waiting = wait_async(pacer, 0);
  CHECK(waiting.wait_for(50ms) == std::future_status::timeout);
  pacer.stop();
  REQUIRE(waiting.wait_for(5s) == std::future_status::ready);
  const auto start = std::chrono::steady_clock::now();
  pacer.wait_for(3'600'000'000'000);
  CHECK(std::chrono::steady_clock::now() - start < 1s);
}

TEST_CASE("replay pacer takes the page's controls and refuses anything else", "[view][pacer]") {
  ReplayPacer pacer;
  CHECK(pacer.apply("pause"));
  CHECK(pacer.state().paused);
  CHECK(pacer.apply("resume"));
  CHECK_FALSE(pacer.state().paused);
  CHECK(pacer.apply("speed 2.5"));
  CHECK(pacer.state().speed == 2.5);
  CHECK(pacer.apply("speed 1000"));
  CHECK(pacer.state().speed == ReplayPacer::kMaxSpeed);
  for (const auto* bad : {"speed", "speed ", "speed -1", "speed 0", "speed nan", "speed 2x", "PAUSE", "", "stop"}) {
    INFO(bad);
    CHECK_FALSE(pacer.apply(bad));
  }
  CHECK(pacer.state().speed == ReplayPacer::kMaxSpeed);
  CHECK(pacer.apply("step"));  // accepted; does nothing while playing
  CHECK_FALSE(pacer.state().paused);
}
