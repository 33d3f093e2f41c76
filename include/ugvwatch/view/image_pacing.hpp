// Which camera frames a viewer is sent: a frame other than the last one sent, and at most one per
// interval. The page shows a small picture beside the scan; more would only cost the pipeline's
// time (docs/view.md).
#pragma once

#include <cstdint>

namespace ugvwatch::view {

class ImagePacing {
 public:
  // interval_ns > 0.
  explicit ImagePacing(std::int64_t interval_ns) : interval_ns_(interval_ns) {}

  // Whether frame `seq`, offered at `now_ns` (a monotonic clock), is to be sent; if it is, it
  // becomes the last one sent.
  [[nodiscard]] bool take(std::uint64_t seq, std::int64_t now_ns) {
    if (sent_any_ && (seq == last_seq_ || now_ns - last_ns_ < interval_ns_)) return false;
    sent_any_ = true;
    last_seq_ = seq;
    last_ns_ = now_ns;
    return true;
  }

 private:
  std::int64_t interval_ns_;
  bool sent_any_ = false;
  std::uint64_t last_seq_ = 0;
  std::int64_t last_ns_ = 0;
};

}  // namespace ugvwatch::view
