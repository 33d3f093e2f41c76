#include "ugvwatch/replay/recorded_camera.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <thread>

#include "ugvwatch/camera/camera_backend.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/replay/camera_replay.hpp"

namespace ugvwatch::replay {

namespace {

using camera::CameraBackend;
using camera::GrabResult;
using camera::OpenCamera;

// Frames of one recording, paced; at its end the recording is opened again.
class RecordedStream final : public OpenCamera {
 public:
  RecordedStream(std::filesystem::path dir, double speed, CameraReplay replay)
      : dir_(std::move(dir)), speed_(speed), replay_(std::move(replay)) {}

  GrabResult grab(std::chrono::milliseconds timeout, Frame& frame) override {
    GrabResult result;
    if (pending_ == nullptr) {
      if (auto read = read_next(); !read) {
        result.kind = GrabResult::Kind::lost;
        result.reason = read.error_text();
        return result;
      }
    }
    const auto now = monotonic_ns();
    const auto due = due_mono_ns(pending_->received_ns);
    const auto timeout_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    if (due - now > timeout_ns) {
      std::this_thread::sleep_for(timeout);
      return result;  // a timeout: the driver loop looks at stop() between two waits
    }
    if (due > now) std::this_thread::sleep_for(std::chrono::nanoseconds(due - now));
    // Stamped as delivered: the time a live laser's scans are paired against.
    const auto exposure_to_arrival = pending_->received_ns - pending_->host_ns;
    frame.width = pending_->width;
    frame.height = pending_->height;
    frame.stride = pending_->stride;
    frame.pixels.assign(pending_->pixels.begin(), pending_->pixels.end());
    frame.received_ns = realtime_ns();
    frame.host_ns = frame.received_ns - exposure_to_arrival;
    // Frames the recording lacks (seq gaps) are frames this camera lost.
    if (last_seq_ && pending_->seq > *last_seq_ + 1) result.dropped = pending_->seq - *last_seq_ - 1;
    last_seq_ = pending_->seq;
    if (last_received_ns_) interval_ns_ = pending_->received_ns - *last_received_ns_;
    last_received_ns_ = pending_->received_ns;
    pending_ = nullptr;
    result.kind = GrabResult::Kind::frame;
    return result;
  }

 private:
  // When a frame recorded at `received_ns` is due: as long after the pass's start as after the
  // pass's first frame in the recording, at `speed`.
  [[nodiscard]] std::int64_t due_mono_ns(std::int64_t received_ns) const {
    if (speed_ <= 0.0) return 0;
    return pass_start_mono_ns_ + static_cast<std::int64_t>(static_cast<double>(received_ns - pass_first_ns_) / speed_);
  }

  // The next frame into pending_; the error says why there is none.
  ugvwatch::Status read_next() {
    pending_ = replay_.next_frame();
    if (pending_ != nullptr) {
      if (!last_received_ns_) start_pass(monotonic_ns());
      return {};
    }
    if (!last_received_ns_)
      return error_message(fmt::format("replay: {}: the recording has no frames", dir_.string()));
    // The end: from the start again, one frame interval after the last frame, seq going on.
    const auto next_start = due_mono_ns(*last_received_ns_ + std::max<std::int64_t>(interval_ns_, 1'000'000));
    auto reopened = CameraReplay::open(dir_);
    if (!reopened) return error_message("replay: " + reopened.error().message);
    replay_ = std::move(reopened).value();
    pending_ = replay_.next_frame();
    if (pending_ == nullptr)
      return error_message(fmt::format("replay: {}: the recording has no frames", dir_.string()));
    last_seq_.reset();
    start_pass(speed_ > 0.0 ? next_start : monotonic_ns());
    return {};
  }

  void start_pass(std::int64_t start_mono_ns) {
    pass_first_ns_ = pending_->received_ns;
    pass_start_mono_ns_ = start_mono_ns;
    last_received_ns_.reset();
  }

  std::filesystem::path dir_;
  double speed_;
  CameraReplay replay_;
  const Frame* pending_ = nullptr;  // read, not yet due
  std::optional<std::uint64_t> last_seq_;
  std::optional<std::int64_t> last_received_ns_;  // of the last frame delivered in this pass
  std::int64_t interval_ns_ = 0;                  // between the last two frames delivered
  std::int64_t pass_first_ns_ = 0;
  std::int64_t pass_start_mono_ns_ = 0;
};

class RecordingBackend final : public CameraBackend {
 public:
  RecordingBackend(std::filesystem::path dir, double speed) : dir_(std::move(dir)), speed_(speed) {}
  [[nodiscard]] std::string_view name() const override { return "replay"; }
  ugvwatch::Result<std::unique_ptr<OpenCamera>> open(const std::atomic<bool>&) override {
    auto replay = CameraReplay::open(dir_);
    if (!replay) return error_message("replay: " + replay.error().message);
    return std::unique_ptr<OpenCamera>(
        std::make_unique<RecordedStream>(dir_, speed_, std::move(replay).value()));
  }

 private:
  std::filesystem::path dir_;
  double speed_;
};

}  // namespace

std::unique_ptr<camera::Camera> make_recorded_camera(std::filesystem::path recording, double speed,
                                                     std::chrono::milliseconds stale_after,
                                                     camera::CameraCallbacks callbacks,
                                                     const camera::CameraTiming& timing) {
  return camera::make_threaded_camera(std::make_unique<RecordingBackend>(std::move(recording), speed),
                                      std::move(callbacks), stale_after, timing);
}

}  // namespace ugvwatch::replay
