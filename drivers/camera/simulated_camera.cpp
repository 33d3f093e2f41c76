#include "ugvwatch/camera/simulated_camera.hpp"

#include <cmath>

#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"

namespace ugvwatch::camera {

namespace {
std::int64_t period_for(double fps) {
  if (!std::isfinite(fps) || fps <= 0.0) {
    spdlog::warn("simulated camera: frame rate {} is not positive; using 1 frame/s", fps);
    fps = 1.0;
  }
  return std::max<std::int64_t>(1, std::llround(1e9 / fps));
}
}  // namespace

SimulatedCamera::SimulatedCamera(double fps, RenderFunction render, CameraCallbacks callbacks)
    : period_ns_(period_for(fps)), render_(std::move(render)), callbacks_(std::move(callbacks)) {}

SimulatedCamera::~SimulatedCamera() {
  stop();
}

void SimulatedCamera::start() {
  if (thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stopping_ = false;
  }
  thread_ = std::thread([this] {
    // The thread's boundary (docs/reliability.md): a render function or a callback that throws
    // ends the simulated stream, reported down with what was thrown; never std::terminate.
    std::string what;
    try {
      run();
      return;
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
      what = "unknown exception";
    }
    spdlog::error("simulated camera failed: {}", what);
    try {
      set_state(SensorState::down, "simulated camera failed: " + what);
    } catch (...) {
      state_ = SensorState::down;
    }
  });
}

void SimulatedCamera::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

CameraCounters SimulatedCamera::counters() const {
  CameraCounters c;
  c.frames = frames_.load();
  return c;
}

void SimulatedCamera::set_state(SensorState state, std::string_view reason) {
  if (state_.exchange(state) == state) return;
  if (callbacks_.on_state) callbacks_.on_state(state, reason);
}

void SimulatedCamera::run() {
  Frame frame;
  std::uint64_t seq = 0;
  // Deadlines from the start, not from the previous frame, so that the rate does not drift.
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t n = 1;; ++n) {
    // The exposure is centred on "now": the frame shows the scene at the time it is stamped with.
    const std::int64_t exposure_ns = realtime_ns();
    frame.seq = seq;
    frame.host_ns = exposure_ns;
    if (render_) render_(exposure_ns, frame);
    frame.seq = seq;
    frame.host_ns = exposure_ns;
    frame.received_ns = realtime_ns();
    if (!frame.empty()) {
      ++seq;
      ++frames_;
      set_state(SensorState::ok, "simulated frames");
      if (callbacks_.on_frame) callbacks_.on_frame(frame);
    }
    // A render slower than the frame period skips the frames it missed rather than bursting.
    const auto now = std::chrono::steady_clock::now();
    const auto period = std::chrono::nanoseconds(period_ns_);
    if (now - (start + period * static_cast<std::int64_t>(n)) > period)
      n = static_cast<std::uint64_t>((now - start) / period) + 1;
    std::unique_lock lock(mutex_);
    const auto due = start + std::chrono::nanoseconds(period_ns_ * static_cast<std::int64_t>(n));
    if (wake_.wait_until(lock, due, [this] { return stopping_; })) break;
  }
  set_state(SensorState::down, "camera stopped");
}

}  // namespace ugvwatch::camera
