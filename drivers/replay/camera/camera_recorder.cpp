#include "ugvwatch/replay/camera_recorder.hpp"

#include <cstring>

namespace ugvwatch::replay {

CameraRecorder::CameraRecorder(RecordingWriter& writer, std::size_t max_frame_bytes, std::size_t slots)
    : writer_(
          slots, "camera recorder", [max_frame_bytes](Slot& s) { s.pixels.reserve(max_frame_bytes); },
          [&writer](const Slot& s) { return writer.append_frame(s.header, s.pixels); }) {}

CameraRecorder::~CameraRecorder() {
  stop();
}

void CameraRecorder::on_frame(const Frame& frame) {
  Slot* slot = writer_.acquire();
  if (slot == nullptr) return;
  slot->header.sequence = frame.seq;
  slot->header.exposure_ns = frame.host_ns;
  slot->header.received_ns = frame.received_ns;
  slot->header.width = static_cast<std::uint32_t>(frame.width);
  slot->header.height = static_cast<std::uint32_t>(frame.height);
  slot->header.format = PixelFormat::mono8;
  slot->header.stride = static_cast<std::uint32_t>(frame.stride);
  slot->pixels.resize(frame.pixels.size());
  if (!frame.pixels.empty()) std::memcpy(slot->pixels.data(), frame.pixels.data(), frame.pixels.size());
  writer_.publish(slot);
  ++frames_;
}

void CameraRecorder::stop() {
  writer_.stop();
}

CameraRecorderCounters CameraRecorder::counters() const {
  return {frames_.load(), writer_.overflows(), writer_.failures()};
}

std::string CameraRecorder::last_error() const {
  return writer_.last_error();
}

}  // namespace ugvwatch::replay
