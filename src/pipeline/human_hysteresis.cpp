#include "ugvwatch/pipeline/human_hysteresis.hpp"

#include <stdexcept>
#include <string>

namespace ugvwatch::pipeline {

HumanHysteresis::HumanHysteresis(HysteresisOptions options) : options_(options), ring_(kScans) {
  if (!(options_.radius_m > 0))
    throw std::invalid_argument("hysteresis: radius must be positive, got " +
                                std::to_string(options_.radius_m));
  if (!(options_.seconds > 0))
    throw std::invalid_argument("hysteresis: seconds must be positive, got " +
                                std::to_string(options_.seconds));
  reserve(16);
}

void HumanHysteresis::reserve(std::size_t humans) {
  for (auto& scan : ring_) scan.humans.reserve(humans);
}

void HumanHysteresis::begin_scan(std::int64_t stamp_ns) {
  if (count_ > 0 && stamp_ns < stamp_ns_) count_ = 0;
  stamp_ns_ = stamp_ns;
  const auto horizon_ns = static_cast<std::int64_t>(options_.seconds * 1e9);
  while (count_ > 0 && stamp_ns - ring_[oldest_].stamp_ns > horizon_ns) {
    oldest_ = (oldest_ + 1) % kScans;
    --count_;
  }
}

bool HumanHysteresis::near_recent(double x, double y) const {
  const double r2 = options_.radius_m * options_.radius_m;
  for (std::size_t k = 0; k < count_; ++k) {
    for (const auto& h : ring_[(oldest_ + k) % kScans].humans) {
      const double dx = h.x - x, dy = h.y - y;
      if (dx * dx + dy * dy <= r2) return true;
    }
  }
  return false;
}

void HumanHysteresis::end_scan(std::span<const SeenHuman> humans) {
  if (count_ == kScans) {
    oldest_ = (oldest_ + 1) % kScans;
    --count_;
  }
  auto& slot = ring_[(oldest_ + count_) % kScans];
  slot.stamp_ns = stamp_ns_;
  slot.humans.assign(humans.begin(), humans.end());
  ++count_;
}

}  // namespace ugvwatch::pipeline
