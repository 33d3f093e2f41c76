#include "ugvwatch/hokuyo/device_clock.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace ugvwatch::hokuyo {

namespace {
constexpr std::int64_t kNsPerMs = 1'000'000;
// A window minimum this far above the fitted line is congestion, not clock: left out of the fit.
constexpr double kOutlierNs = 2'000'000.0;
}  // namespace

void DeviceClock::begin_session() {
  session_samples_.clear();
  session_anchored_ = false;
  latency_ns_.reset();
  current_window_.reset();
  windows_.clear();
}

void DeviceClock::add_sync_sample(std::int64_t host_sent_ns, std::int64_t host_received_ns,
                                  std::uint32_t raw_device_ms) {
  if (host_received_ns < host_sent_ns) return;
  session_samples_.push_back({host_sent_ns + (host_received_ns - host_sent_ns) / 2,
                              host_received_ns - host_sent_ns, raw_device_ms});
}

void DeviceClock::finish_sync() {
  if (session_samples_.empty()) return;
  const auto best = std::min_element(session_samples_.begin(), session_samples_.end(),
                                     [](const auto& a, const auto& b) { return a.rtt_ns < b.rtt_ns; });
  best_rtt_ns_ = best->rtt_ns;
  anchor(best->raw_ms, best->host_mid_ns);
  first_scan_after_sync_ = true;
  session_samples_.clear();
}

void DeviceClock::anchor(std::uint32_t raw_ms, std::int64_t host_ns) {
  std::int64_t unwrapped = raw_ms;
  if (anchored_) {
    // Where the previous mapping puts this host time on the unwrapped device axis.
    const double expected_ms =
        static_cast<double>(host_ns - offset_ns_ + static_cast<std::int64_t>(drift_ * static_cast<double>(reference_device_ns_))) /
        (1.0 + drift_) / static_cast<double>(kNsPerMs);
    const auto wraps = std::llround((expected_ms - static_cast<double>(raw_ms)) / static_cast<double>(kWrapMs));
    const auto same_clock = static_cast<std::int64_t>(raw_ms) + wraps * kWrapMs;
    if (std::abs(static_cast<double>(same_clock) - expected_ms) < static_cast<double>(kSameClockToleranceMs)) {
      unwrapped = same_clock;
    } else {
      unwrapped = std::llround(expected_ms);  // the sensor restarted its counter
      drift_ = 0.0;
    }
    unwrapped = std::max(unwrapped, last_unwrapped_ms_ + 1);
  }
  epoch_ms_ = unwrapped - raw_ms;
  last_raw_ms_ = raw_ms;
  last_unwrapped_ms_ = unwrapped;
  const std::int64_t device_ns = unwrapped * kNsPerMs;
  offset_ns_ = host_ns - device_ns;
  reference_device_ns_ = device_ns;
  sync_offset_ns_ = offset_ns_;
  anchored_ = true;
  session_anchored_ = true;
}

std::int64_t DeviceClock::unwrap(std::uint32_t raw_ms, std::int64_t received_ns) {
  const auto unwrapped = unwrap_counter(raw_ms, received_ns);
  last_scan_ms_ = unwrapped;
  return unwrapped;
}

std::int64_t DeviceClock::unwrap_counter(std::uint32_t raw_ms, std::int64_t received_ns) {
  if (session_anchored_ && first_scan_after_sync_) {
    first_scan_after_sync_ = false;
    // A scan that began before the TM exchange ended carries a stamp behind the anchor by less
    // than a scan or two: the same counter, not one reset under us.
    const auto behind = (static_cast<std::int64_t>(last_raw_ms_) - raw_ms + kWrapMs) % kWrapMs;
    const auto period_ms = scan_period_ns_ > 0 ? scan_period_ns_ / kNsPerMs : 100;
    if (behind > 0 && behind <= 2 * period_ms + 1 && last_unwrapped_ms_ - behind > last_scan_ms_) {
      last_unwrapped_ms_ -= behind;
      last_raw_ms_ = raw_ms;
      return last_unwrapped_ms_;
    }
  }
  if (!session_anchored_) {
    // No TM exchange this session: the scan arrived about one period after its stamp.
    anchor(raw_ms, received_ns - scan_period_ns_);
    return last_unwrapped_ms_;
  }
  const auto forward = (static_cast<std::int64_t>(raw_ms) - last_raw_ms_ + kWrapMs) % kWrapMs;
  if (forward < kWrapMs / 2) {
    last_unwrapped_ms_ += forward;
  } else {
    // The counter went backwards within a session: it was reset under us. Re-anchor on host time.
    session_anchored_ = false;
    anchor(raw_ms, received_ns - scan_period_ns_);
    latency_ns_.reset();
    windows_.clear();
    current_window_.reset();
  }
  last_raw_ms_ = raw_ms;
  return last_unwrapped_ms_;
}

std::int64_t DeviceClock::host_ns_of(std::int64_t unwrapped_device_ms) const {
  const std::int64_t device_ns = unwrapped_device_ms * kNsPerMs;
  return device_ns + offset_ns_ +
         static_cast<std::int64_t>(std::llround(drift_ * static_cast<double>(device_ns - reference_device_ns_)));
}

DeviceClock::Stamp DeviceClock::on_scan(std::uint32_t raw_device_ms, std::int64_t received_ns) {
  const auto device_ms = unwrap(raw_device_ms, received_ns);
  track_drift(device_ms * kNsPerMs, received_ns);
  return {device_ms, host_ns_of(device_ms)};
}

void DeviceClock::track_drift(std::int64_t device_ns, std::int64_t received_ns) {
  const std::int64_t apparent = received_ns - device_ns;
  if (!current_window_ || device_ns - current_window_->device_ns >= kWindowNs) {
    if (current_window_) {
      windows_.push_back(*current_window_);  // full: the oldest goes
      if (!latency_ns_) latency_ns_ = windows_.front().apparent_offset_ns - sync_offset_ns_;
      refit();
    }
    current_window_ = WindowMinimum{device_ns, apparent};
  } else if (apparent < current_window_->apparent_offset_ns) {
    current_window_->apparent_offset_ns = apparent;
  }
}

void DeviceClock::refit() {
  if (windows_.size() < kMinWindowsForDrift || !latency_ns_) return;
  const double x0 = static_cast<double>(windows_.front().device_ns);
  const double y0 = static_cast<double>(windows_.front().apparent_offset_ns);
  std::array<bool, kMaxWindows> used;
  used.fill(true);
  double slope = 0.0;
  double intercept = 0.0;
  for (int pass = 0; pass < 2; ++pass) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < windows_.size(); ++i) {
      if (!used[i]) continue;
      const double x = static_cast<double>(windows_[i].device_ns) - x0;
      const double y = static_cast<double>(windows_[i].apparent_offset_ns) - y0;
      n += 1;
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
    const double denom = n * sxx - sx * sx;
    if (n < static_cast<double>(kMinWindowsForDrift) || denom <= 0) return;
    slope = (n * sxy - sx * sy) / denom;
    intercept = (sy - slope * sx) / n;
    for (std::size_t i = 0; i < windows_.size(); ++i) {
      const double x = static_cast<double>(windows_[i].device_ns) - x0;
      const double y = static_cast<double>(windows_[i].apparent_offset_ns) - y0;
      used[i] = (y - (intercept + slope * x)) < kOutlierNs;
    }
  }
  // The line is apparent = (offset + latency) at x0 + slope * (x - x0); the mapping is the line less
  // the latency constant.
  const auto last_device_ns = windows_.back().device_ns;
  const double line_at_last = y0 + intercept + slope * (static_cast<double>(last_device_ns) - x0);
  drift_ = slope;
  reference_device_ns_ = last_device_ns;
  offset_ns_ = static_cast<std::int64_t>(std::llround(line_at_last)) - *latency_ns_;
}

}  // namespace ugvwatch::hokuyo
