#include "ugvwatch/pipeline/alarm_confirmation.hpp"

#include <stdexcept>
#include <string>

namespace ugvwatch::pipeline {

AlarmConfirmation::AlarmConfirmation(AlarmConfirmationOptions options) : options_(options) {
  if (options_.hits < 1 || options_.hits > options_.scans)
    throw std::invalid_argument("alarm confirmation: need 1 <= hits <= scans, got hits " +
                                std::to_string(options_.hits) + " of " + std::to_string(options_.scans) +
                                " scans");
  if (!(options_.radius_m > 0))
    throw std::invalid_argument("alarm confirmation: radius must be positive, got " +
                                std::to_string(options_.radius_m));
  history_.resize(static_cast<std::size_t>(options_.scans - 1));
  for (auto& scan : history_) scan.reserve(16);
}

void AlarmConfirmation::reserve(std::size_t humans) {
  for (auto& scan : history_) scan.reserve(humans);
}

void AlarmConfirmation::reset() {
  for (auto& scan : history_) scan.clear();
  next_ = 0;
  filled_ = 0;
}

bool AlarmConfirmation::near_one_of(const SeenHuman& h, const std::vector<SeenHuman>& scan) const {
  const double r2 = options_.radius_m * options_.radius_m;
  for (const auto& q : scan) {
    const double dx = q.x - h.x, dy = q.y - h.y;
    if (dx * dx + dy * dy <= r2) return true;
  }
  return false;
}

bool AlarmConfirmation::update(std::span<const SeenHuman> humans) {
  bool confirmed = false;
  const auto needed = static_cast<std::size_t>(options_.hits);
  for (const auto& h : humans) {
    if (!h.in_zone) continue;
    std::size_t seen = 1;  // this scan
    for (std::size_t k = 0; k < filled_ && seen < needed; ++k) seen += near_one_of(h, history_[k]) ? 1 : 0;
    if (seen >= needed) {
      confirmed = true;
      break;
    }
  }
  if (!history_.empty()) {
    auto& slot = history_[next_];
    slot.assign(humans.begin(), humans.end());
    next_ = (next_ + 1) % history_.size();
    if (filled_ < history_.size()) ++filled_;
  }
  return confirmed;
}

}  // namespace ugvwatch::pipeline
