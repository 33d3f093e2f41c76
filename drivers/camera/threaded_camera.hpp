// The driver loop every live backend shares: open with exponential back-off, grab, stamp the seq,
// watch for silence (stale after the configured timeout, reopen after CameraTiming::lost_after),
// report state changes, count. The backend only knows its device.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "ugvwatch/camera/camera_backend.hpp"
#include "ugvwatch/camera/camera.hpp"

namespace ugvwatch::camera {

class ThreadedCamera final : public Camera {
 public:
  ThreadedCamera(std::unique_ptr<CameraBackend> backend, CameraCallbacks callbacks,
                 std::chrono::milliseconds stale_after, const CameraTiming& timing);
  ~ThreadedCamera() override;

  void start() override;
  void stop() override;
  [[nodiscard]] CameraCounters counters() const override;
  [[nodiscard]] SensorState state() const override { return state_.load(); }
  [[nodiscard]] std::string_view backend() const override { return backend_->name(); }

 private:
  // The thread: drive() inside a boundary that no exception passes.
  void run();
  void drive();
  // Streams from an open camera until it is lost, goes silent or stop() is called.
  void stream(OpenCamera& open_camera);
  void set_state(SensorState state, std::string_view reason);
  // Sleeps up to `duration`; false when stop() interrupted it.
  bool sleep_for(std::chrono::milliseconds duration);

  std::unique_ptr<CameraBackend> backend_;
  CameraCallbacks callbacks_;
  std::chrono::milliseconds stale_after_;
  CameraTiming timing_;

  std::atomic<SensorState> state_{SensorState::down};
  std::atomic<bool> stop_requested_{false};
  std::atomic<std::uint64_t> frames_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> reconnects_{0};
  std::atomic<std::uint64_t> open_failures_{0};
  std::atomic<std::uint64_t> conversion_errors_{0};

  std::uint64_t next_seq_ = 0;  // driver thread only
  Frame frame_;                 // driver thread only; its buffer is reused for every frame
  std::string last_open_error_;

  std::mutex sleep_mutex_;
  std::condition_variable sleep_wake_;
  std::thread thread_;
};

}  // namespace ugvwatch::camera
