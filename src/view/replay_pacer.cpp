#include "ugvwatch/view/replay_pacer.hpp"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <string>

namespace ugvwatch::view {

namespace {
double clamp_speed(double speed) {
  if (!std::isfinite(speed)) return 1.0;
  return std::clamp(speed, ReplayPacer::kMinSpeed, ReplayPacer::kMaxSpeed);
}
}  // namespace

ReplayPacer::ReplayPacer(double speed, bool paused) : speed_(clamp_speed(speed)), paused_(paused) {}

void ReplayPacer::wait_for(std::int64_t recorded_ns) {
  std::unique_lock lock(mutex_);
  for (;;) {
    if (stopped_) return;
    if (paused_) {
      if (steps_ > 0) {
        --steps_;
        break;
      }
      changed_.wait(lock);
      continue;
    }
    // A first cycle, one recorded before the last (a new pass), or after a long gap: playing
    // starts afresh from it.
    if (!anchor_ || recorded_ns < anchor_->first || (last_ns_ && recorded_ns - *last_ns_ > kMaxGapNs)) {
      anchor_.emplace(recorded_ns, Clock::now());
      break;
    }
    const auto due = anchor_->second + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                           static_cast<double>(recorded_ns - anchor_->first) / speed_));
    if (Clock::now() >= due) break;
    changed_.wait_until(lock, due);
  }
  last_ns_ = recorded_ns;
  if (paused_) anchor_.reset();
}

void ReplayPacer::pause() {
  std::lock_guard lock(mutex_);
  paused_ = true;
  anchor_.reset();
}

void ReplayPacer::resume() {
  {
    std::lock_guard lock(mutex_);
    paused_ = false;
    steps_ = 0;
    anchor_.reset();
  }
  changed_.notify_all();
}

void ReplayPacer::step() {
  {
    std::lock_guard lock(mutex_);
    if (!paused_) return;
    steps_ = std::min(steps_ + 1, 1000);
  }
  changed_.notify_all();
}

void ReplayPacer::set_speed(double speed) {
  {
    std::lock_guard lock(mutex_);
    speed_ = clamp_speed(speed);
    // From the last cycle shown, now, at the new speed.
    if (last_ns_) {
      anchor_.emplace(*last_ns_, Clock::now());
    } else {
      anchor_.reset();
    }
  }
  changed_.notify_all();
}

void ReplayPacer::stop() {
  {
    std::lock_guard lock(mutex_);
    stopped_ = true;
  }
  changed_.notify_all();
}

bool ReplayPacer::apply(std::string_view control) {
  if (control == "pause") {
    pause();
  } else if (control == "resume") {
    resume();
  } else if (control == "step") {
    step();
  } else if (control.starts_with("speed ")) {
    const std::string value(control.substr(6));
    char* end = nullptr;
    const double speed = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(speed) || speed <= 0) return false;
    set_speed(speed);
  } else {
    return false;
  }
  return true;
}

ReplayState ReplayPacer::state() const {
  std::lock_guard lock(mutex_);
  return {paused_, speed_};
}

}  // namespace ugvwatch::view
