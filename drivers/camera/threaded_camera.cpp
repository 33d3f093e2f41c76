#include "threaded_camera.hpp"

#include <algorithm>

#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"

namespace ugvwatch::camera {

namespace {
constexpr std::int64_t kNsPerMs = 1'000'000;
}

ThreadedCamera::ThreadedCamera(std::unique_ptr<CameraBackend> backend, CameraCallbacks callbacks,
                               std::chrono::milliseconds stale_after, const CameraTiming& timing)
    : backend_(std::move(backend)),
      callbacks_(std::move(callbacks)),
      stale_after_(stale_after),
      timing_(timing) {}

ThreadedCamera::~ThreadedCamera() {
  stop();
}

void ThreadedCamera::start() {
  if (thread_.joinable()) return;
  stop_requested_ = false;
  thread_ = std::thread([this] { run(); });
}

void ThreadedCamera::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(sleep_mutex_);
    stop_requested_ = true;
  }
  sleep_wake_.notify_all();
  thread_.join();
}

CameraCounters ThreadedCamera::counters() const {
  return {frames_.load(), dropped_.load(), reconnects_.load(), open_failures_.load(),
          conversion_errors_.load()};
}

void ThreadedCamera::set_state(SensorState state, std::string_view reason) {
  if (state_.exchange(state) == state) return;
  if (state == SensorState::ok) {
    spdlog::info("camera {}: {}", backend_->name(), reason);
  } else {
    spdlog::warn("camera {} {}: {}", backend_->name(), to_string(state), reason);
  }
  if (callbacks_.on_state) callbacks_.on_state(state, reason);
}

bool ThreadedCamera::sleep_for(std::chrono::milliseconds duration) {
  std::unique_lock lock(sleep_mutex_);
  return !sleep_wake_.wait_for(lock, duration, [this] { return stop_requested_.load(); });
}

void ThreadedCamera::run() {
  // The driver thread's boundary (docs/reliability.md): an exception from the backend or from a
  // callback closes the camera (the stack unwinds through it), reports it down with what was
  // thrown, and the loop starts again after the longest back-off, as for a camera that failed.
  while (!stop_requested_) {
    std::string what;
    try {
      drive();
      return;
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
      what = "unknown exception";
    }
    spdlog::error("camera {}: driver failed: {}", backend_->name(), what);
    try {
      set_state(SensorState::down, fmt::format("{}: driver failed: {}", backend_->name(), what));
    } catch (...) {
      state_ = SensorState::down;  // the state callback itself threw: the state is still true
    }
    if (!sleep_for(timing_.backoff_max)) break;
  }
  state_ = SensorState::down;
}

void ThreadedCamera::drive() {
  // The heartbeat shows "down" until the first frame: the camera is not there yet.
  if (callbacks_.on_state) callbacks_.on_state(SensorState::down, "opening the camera");
  auto backoff = timing_.backoff_min;
  bool opened_before = false;
  while (!stop_requested_) {
    auto opened = backend_->open(stop_requested_);
    if (stop_requested_) break;
    if (!opened || !*opened) {
      const std::string error = opened ? std::string() : opened.error_text();
      // The same failure every few seconds for hours would flood the journal: log it on change.
      if (error != last_open_error_) {
        spdlog::warn("{} (retrying with back-off up to {} ms)", error, timing_.backoff_max.count());
        last_open_error_ = error;
        // Already down, but for a new reason (the camera vanished, now it is not found): say so.
        if (state_.exchange(SensorState::down) == SensorState::down && callbacks_.on_state) {
          callbacks_.on_state(SensorState::down, error);
        }
      }
      set_state(SensorState::down, error);
      // Counted after the report, so whoever sees the count move also sees why.
      ++open_failures_;
      if (!sleep_for(backoff)) break;
      backoff = std::min(backoff * 2, timing_.backoff_max);
      continue;
    }
    last_open_error_.clear();
    if (opened_before) ++reconnects_;
    opened_before = true;
    stream(**opened);
    opened->reset();  // closes the device before waiting
    if (stop_requested_) break;
    // A camera that was streaming gets a quick first retry; repeated failures back off from there.
    backoff = timing_.backoff_min;
    if (!sleep_for(backoff)) break;
  }
  set_state(SensorState::down, "camera stopped");
}

void ThreadedCamera::stream(OpenCamera& open_camera) {
  std::int64_t last_frame_mono = monotonic_ns();
  std::uint64_t bad_frames_logged = 0;
  while (!stop_requested_) {
    GrabResult result = open_camera.grab(timing_.grab_timeout, frame_);
    if (result.dropped > 0) {
      dropped_ += result.dropped;
      next_seq_ += result.dropped;
    }
    const std::int64_t now = monotonic_ns();
    switch (result.kind) {
      case GrabResult::Kind::frame:
        frame_.seq = next_seq_++;
        last_frame_mono = now;
        ++frames_;
        set_state(SensorState::ok, "streaming");
        if (callbacks_.on_frame) callbacks_.on_frame(frame_);
        break;
      case GrabResult::Kind::bad_frame:
        // A frame that cannot be converted is a frame lost to the consumer: it keeps its seq.
        ++next_seq_;
        ++conversion_errors_;
        if (bad_frames_logged++ % 100 == 0) spdlog::warn("camera {}: {}", backend_->name(), result.reason);
        break;
      case GrabResult::Kind::lost:
        open_camera.abandon();
        set_state(SensorState::down, result.reason);
        return;
      case GrabResult::Kind::timeout:
        break;
    }
    const std::int64_t silent_ms = (now - last_frame_mono) / kNsPerMs;
    if (silent_ms >= timing_.lost_after.count()) {
      open_camera.abandon();
      set_state(SensorState::down,
                fmt::format("{}: no frame for {} ms, reopening the camera", backend_->name(), silent_ms));
      return;
    }
    if (silent_ms > stale_after_.count() && state_.load() == SensorState::ok) {
      set_state(SensorState::stale, fmt::format("{}: no frame for {} ms", backend_->name(), silent_ms));
    }
  }
}

}  // namespace ugvwatch::camera
