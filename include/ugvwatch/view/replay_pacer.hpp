// Paces a replay for a person watching it (`ugvwatch view --replay`, docs/view.md): each cycle
// waits until its recorded time, divided by the speed, has passed since playing (re)started;
// paused, cycles wait until resumed, or go one at a time on step(). The replay behind it runs as
// fast as it may and is held back only here, on the pipeline thread, so pausing loses nothing and
// a step is exactly one scan. Gaps in the recording longer than kMaxGap are not waited out.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string_view>

#include "ugvwatch/view/cycle_message.hpp"

namespace ugvwatch::view {

class ReplayPacer {
 public:
  static constexpr double kMinSpeed = 0.01;
  static constexpr double kMaxSpeed = 100.0;
  static constexpr std::int64_t kMaxGapNs = 2'000'000'000;

  explicit ReplayPacer(double speed = 1.0, bool paused = false);

  // Blocks the caller until the cycle recorded at `recorded_ns` is due; returns at once once
  // stopped.
  void wait_for(std::int64_t recorded_ns);

  void pause();
  void resume();
  // While paused: lets one more cycle through.
  void step();
  // Clamped to [kMinSpeed, kMaxSpeed]; playing goes on from the current cycle at the new speed.
  void set_speed(double speed);
  // Releases every wait for good (the viewer stops).
  void stop();

  // A control message of the page: "pause", "resume", "step" or "speed X". Returns false, and
  // changes nothing, for anything else.
  bool apply(std::string_view control);

  [[nodiscard]] ReplayState state() const;

 private:
  using Clock = std::chrono::steady_clock;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  double speed_;
  bool paused_;
  bool stopped_ = false;
  int steps_ = 0;  // cycles let through while paused
  // Playing since (recorded, wall); unset: the next cycle starts it.
  std::optional<std::pair<std::int64_t, Clock::time_point>> anchor_;
  std::optional<std::int64_t> last_ns_;  // the last cycle let through
};

}  // namespace ugvwatch::view
