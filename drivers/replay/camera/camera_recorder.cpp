#include "ugvwatch/camera/camera_recorder.hpp"

#include <cstring>

#include "ugvwatch/common/logging.hpp"

namespace ugvwatch::camera {

CameraRecorder::CameraRecorder(replay::RecordingWriter& writer, std::size_t max_frame_bytes,
                               std::size_t slots)
    : writer_(writer), queue_(std::max<std::size_t>(slots, 1)) {
  // Reserve every slot up front: after this, recording frames of that size allocates nothing.
  std::vector<Slot*> taken;
  while (Slot* s = queue_.try_acquire()) {
    s->pixels.reserve(max_frame_bytes);
    taken.push_back(s);
  }
  for (Slot* s : taken) queue_.release(s);
  thread_ = std::thread([this] { write_loop(); });
}

CameraRecorder::~CameraRecorder() {
  stop();
}

void CameraRecorder::on_frame(const Frame& frame) {
  if (stopping_.load(std::memory_order_relaxed)) return;
  Slot* slot = queue_.try_acquire();
  if (slot == nullptr) {
    ++overflows_;
    return;
  }
  slot->header.sequence = frame.seq;
  slot->header.exposure_ns = frame.host_ns;
  slot->header.received_ns = frame.received_ns;
  slot->header.width = static_cast<std::uint32_t>(frame.width);
  slot->header.height = static_cast<std::uint32_t>(frame.height);
  slot->header.format = replay::PixelFormat::mono8;
  slot->header.stride = static_cast<std::uint32_t>(frame.stride);
  slot->pixels.resize(frame.pixels.size());
  if (!frame.pixels.empty()) std::memcpy(slot->pixels.data(), frame.pixels.data(), frame.pixels.size());
  queue_.publish(slot);
  ++frames_;
}

void CameraRecorder::write_loop() {
  for (;;) {
    Slot* slot = queue_.pop_for(std::chrono::milliseconds(50));
    if (slot == nullptr) {
      if (stopping_.load()) break;
      continue;
    }
    // An exception is a failed write like any other (docs/reliability.md): counted, and the
    // writer thread goes on.
    replay::Status status;
    try {
      status = writer_.append_frame(slot->header, slot->pixels);
    } catch (const std::exception& e) {
      status = replay::Error{std::string("writing failed: ") + e.what()};
    }
    queue_.release(slot);
    if (!status.ok()) {
      if (failures_++ % 100 == 0) spdlog::error("camera recorder: {}", status.error().message);
      std::lock_guard lock(error_mutex_);
      last_error_ = status.error().message;
    }
  }
}

void CameraRecorder::stop() {
  if (!thread_.joinable()) return;
  stopping_ = true;
  // The writer leaves only after a wait that found the queue empty with stopping_ already set, so
  // every frame published before stop() is written.
  thread_.join();
}

CameraRecorderCounters CameraRecorder::counters() const {
  return {frames_.load(), overflows_.load(), failures_.load()};
}

std::string CameraRecorder::last_error() const {
  std::lock_guard lock(error_mutex_);
  return last_error_;
}

}  // namespace ugvwatch::camera
