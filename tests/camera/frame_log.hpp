// Collects what a camera delivers on its thread, for the test thread to look at.
#pragma once

#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ugvwatch/camera/camera.hpp"

namespace ugvwatch::testing {

class FrameLog {
 public:
  camera::CameraCallbacks callbacks() {
    return {[this](const Frame& f) {
              std::lock_guard lock(mutex_);
              frames_.push_back(f);
            },
            [this](SensorState s, std::string_view reason) {
              std::lock_guard lock(mutex_);
              states_.emplace_back(s, std::string(reason));
            }};
  }

  std::size_t frame_count() {
    std::lock_guard lock(mutex_);
    return frames_.size();
  }
  std::vector<Frame> frames() {
    std::lock_guard lock(mutex_);
    return frames_;
  }
  std::vector<std::pair<SensorState, std::string>> states() {
    std::lock_guard lock(mutex_);
    return states_;
  }
  // The last state reported, or nullopt-like `off` if none yet.
  SensorState last_state() {
    std::lock_guard lock(mutex_);
    return states_.empty() ? SensorState::off : states_.back().first;
  }
  // Whether `state` was reported at or after the `from`-th report: what the driver said, where
  // state() is only what it says at the moment of asking (a loaded machine can make a streaming
  // camera "stale" for a moment).
  bool reported(SensorState state, std::size_t from = 0) {
    std::lock_guard lock(mutex_);
    for (std::size_t i = from; i < states_.size(); ++i)
      if (states_[i].first == state) return true;
    return false;
  }
  // Whether `state` was reported with a reason that contains `text`, at any time: later reports
  // (a retry that failed again) do not hide it.
  bool reported_with_reason(SensorState state, std::string_view text) {
    std::lock_guard lock(mutex_);
    for (const auto& [s, reason] : states_)
      if (s == state && reason.find(text) != std::string::npos) return true;
    return false;
  }
  std::size_t report_count() {
    std::lock_guard lock(mutex_);
    return states_.size();
  }
  std::string last_reason() {
    std::lock_guard lock(mutex_);
    return states_.empty() ? std::string() : states_.back().second;
  }

 private:
  std::mutex mutex_;
  std::vector<Frame> frames_;
  std::vector<std::pair<SensorState, std::string>> states_;
};

}  // namespace ugvwatch::testing
