#include "ugvwatch/common/repeat_limiter.hpp"

namespace ugvwatch {

bool RepeatLimiter::admit(std::int64_t now_ns) {
  if (logged_any_ && now_ns - last_logged_ns_ < interval_ns_) {
    ++suppressed_;
    return false;
  }
  note_.clear();
  if (suppressed_ > 0) note_ = " (" + std::to_string(suppressed_) + " more since)";
  logged_any_ = true;
  last_logged_ns_ = now_ns;
  suppressed_ = 0;
  return true;
}

}  // namespace ugvwatch
