#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/replay/replay_clock.hpp"

using ugvwatch::replay::ReplayClock;

namespace {

ReplayClock make_clock(double speed) {
  auto clock = ReplayClock::create(speed);
  REQUIRE(clock.ok());
  return clock.value();
}

}  // namespace

TEST_CASE("replay: at recorded speed deadlines keep the recorded gaps", "[replay][clock]") {
  auto clock = make_clock(1.0);
  CHECK(clock.deadline_ns(1'000'000, 100) == 100);  // the first event anchors the replay
  CHECK(clock.deadline_ns(1'000'500, 150) == 600);
  CHECK(clock.deadline_ns(1'003'500, 200) == 3600);
}

TEST_CASE("replay: a speed factor divides the recorded gaps", "[replay][clock]") {
  auto twice = make_clock(2.0);
  CHECK(twice.deadline_ns(0, 1000) == 1000);
  CHECK(twice.deadline_ns(500, 1000) == 1250);
  CHECK(twice.deadline_ns(4000, 1000) == 3000);

  auto half = make_clock(0.5);
  CHECK(half.deadline_ns(10, 0) == 0);
  CHECK(half.deadline_ns(110, 0) == 200);
}

TEST_CASE("replay: delay is what remains until the deadline, and zero when late", "[replay][clock]") {
  auto clock = make_clock(1.0);
  CHECK(clock.delay_ns(5000, 10'000) == 0);
  CHECK(clock.delay_ns(6000, 10'200) == 800);   // due at 11'000
  CHECK(clock.delay_ns(7000, 13'000) == 0);     // due at 12'000: late, deliver now
  CHECK(clock.delay_ns(9000, 13'000) == 1000);  // due at 14'000: lateness is not carried over
}

TEST_CASE("replay: speed 0 never waits", "[replay][clock]") {
  auto clock = make_clock(0.0);
  CHECK(clock.delay_ns(0, 5) == 0);
  CHECK(clock.delay_ns(1'000'000'000, 6) == 0);
  CHECK(clock.deadline_ns(2'000'000'000, 7) == 7);
}

TEST_CASE("replay: a recorded stamp going backwards adds no delay and does not shift later events",
          "[replay][clock]") {
  auto clock = make_clock(1.0);
  CHECK(clock.deadline_ns(1000, 0) == 0);
  CHECK(clock.deadline_ns(2000, 0) == 1000);
  CHECK(clock.deadline_ns(1500, 0) == 1000);  // host clock stepped back by 500 during recording
  CHECK(clock.deadline_ns(2500, 0) == 2000);  // 1000 ns after the previous event
}

TEST_CASE("replay: deadlines do not drift: rounding is not accumulated per event", "[replay][clock]") {
  auto clock = make_clock(3.0);
  for (std::int64_t i = 0; i < 3000; ++i) {
    // 1 ns apart at triple speed: a per-step rounding would stay at the anchor forever.
    REQUIRE(clock.deadline_ns(i, 0) == std::llround(static_cast<double>(i) / 3.0));
  }

  auto long_replay = make_clock(1.0);
  constexpr std::int64_t kScanPeriod = 25'000'000;
  const std::int64_t start = 1'765'700'000'000'000'000;
  std::int64_t last = 0;
  for (std::int64_t i = 0; i < 1'000'000; ++i) last = long_replay.deadline_ns(start + i * kScanPeriod, 42);
  CHECK(last == 42 + 999'999 * kScanPeriod);  // about seven hours of scans, to the nanosecond
}

TEST_CASE("replay: invalid speeds are refused with a clear message", "[replay][clock]") {
  for (const double speed :
       {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    auto clock = ReplayClock::create(speed);
    REQUIRE_FALSE(clock.ok());
    CHECK_THAT(clock.error().message, Catch::Matchers::Contains("replay speed"));
  }
}

TEST_CASE("replay: wait_until_due does not return before the deadline", "[replay][clock]") {
  auto clock = make_clock(1.0);
  const std::int64_t before = ugvwatch::monotonic_ns();
  clock.wait_until_due(0);
  clock.wait_until_due(3'000'000);  // 3 ms after the first event
  CHECK(ugvwatch::monotonic_ns() >= before + 3'000'000);
}
