// The rule both viewers' image senders follow (the replay viewer and the daemon's debug stream).
// Cost: microseconds.
#include <catch2/catch.hpp>

#include "ugvwatch/view/image_pacing.hpp"

using ugvwatch::view::ImagePacing;

TEST_CASE("image pacing: a new frame at most once per interval, never the same frame twice",
          "[view][image]") {
  constexpr std::int64_t ms = 1'000'000;
  ImagePacing pacing(200 * ms);
  CHECK(pacing.take(0, 1'000 * ms));        // the first frame, whatever its number
  CHECK_FALSE(pacing.take(0, 1'500 * ms));  // the same frame again, however late
  CHECK_FALSE(pacing.take(1, 1'100 * ms));  // a new frame inside the interval
  CHECK_FALSE(pacing.take(2, 1'199 * ms));
  CHECK(pacing.take(3, 1'200 * ms));        // a new frame once the interval has passed
  CHECK_FALSE(pacing.take(4, 1'300 * ms));  // measured from the last frame sent, not the last offered
  CHECK(pacing.take(5, 1'400 * ms));
  CHECK(pacing.take(4, 2'000 * ms));  // numbers need not grow: a restarted camera counts from 0 again
}
