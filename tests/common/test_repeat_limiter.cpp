// RepeatLimiter: a warning repeated at the data's rate is logged at once, then at most once per
// interval with the count of the ones left out (docs/reliability.md, "Logs").
#include <catch2/catch.hpp>

#include "ugvwatch/common/repeat_limiter.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {
constexpr std::int64_t ms = 1'000'000;
}

TEST_CASE("RepeatLimiter: the first occurrence is logged at once, without a note", "[common][rate]") {
  RepeatLimiter limiter(10s);
  CHECK(limiter.admit(5 * ms));
  CHECK(limiter.note().empty());
}

TEST_CASE("RepeatLimiter: 40 Hz for 25 s gives one line at first, then one every 10 s", "[common][rate]") {
  RepeatLimiter limiter(10s);
  std::vector<std::int64_t> logged_at;
  std::vector<std::string> notes;
  for (std::int64_t k = 0; k < 1000; ++k) {
    const auto now = 1'000 * ms + k * 25 * ms;
    if (limiter.admit(now)) {
      logged_at.push_back(now);
      notes.push_back(limiter.note());
    }
  }
  REQUIRE(logged_at.size() == 3);
  CHECK(logged_at[1] - logged_at[0] == 10'000 * ms);
  CHECK(logged_at[2] - logged_at[1] == 10'000 * ms);
  CHECK(notes[0].empty());
  CHECK(notes[1] == " (399 more since)");  // 400 occurrences in 10 s, one of them logged
  CHECK(notes[2] == " (399 more since)");
  CHECK(limiter.suppressed() == 199);      // the last 5 s, not logged yet
}

TEST_CASE("RepeatLimiter: after a quiet interval the next occurrence is logged at once", "[common][rate]") {
  RepeatLimiter limiter(1s);
  CHECK(limiter.admit(0));
  CHECK_FALSE(limiter.admit(100 * ms));
  CHECK_FALSE(limiter.admit(999 * ms));
  CHECK(limiter.admit(60'000 * ms));
  CHECK(limiter.note() == " (2 more since)");
  CHECK(limiter.admit(70'000 * ms));
  CHECK(limiter.note().empty());
}
