#include "ugvwatch/replay/camera_replay.hpp"

#include <cstring>

#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/replay/replay_clock.hpp"

namespace ugvwatch::replay {

namespace {

using camera::SourceFormat;
using camera::SourceImage;

std::optional<SourceFormat> source_format(PixelFormat format) {
  switch (format) {
    case PixelFormat::mono8:
      return SourceFormat::mono8;
    case PixelFormat::mono16:
      return SourceFormat::mono16_le;
    case PixelFormat::bayer_rggb8:
      return SourceFormat::bayer_rggb8;
    case PixelFormat::bayer_bggr8:
      return SourceFormat::bayer_bggr8;
    case PixelFormat::bayer_gbrg8:
      return SourceFormat::bayer_gbrg8;
    case PixelFormat::bayer_grbg8:
      return SourceFormat::bayer_grbg8;
    case PixelFormat::rgb24:
      return SourceFormat::rgb8;
    case PixelFormat::bgr24:
      return SourceFormat::bgr8;
    case PixelFormat::yuyv:
      return SourceFormat::yuyv;
  }
  return std::nullopt;
}

}  // namespace

Result<CameraReplay> CameraReplay::open(const std::filesystem::path& dir) {
  auto reader = RecordingReader::open(dir);
  if (!reader) return reader.error();
  if (!reader->has_camera()) {
    return Error{fmt::format("recording {} has no camera stream (camera.rec)", dir.string())};
  }
  return CameraReplay(std::move(reader.value()));
}

CameraReplay::CameraReplay(RecordingReader reader) : reader_(std::move(reader)) {}

const Frame* CameraReplay::next_frame() {
  while (auto record = reader_.next_frame()) {
    const FrameHeader& h = record->header;
    const auto format = source_format(h.format);
    ugvwatch::Status converted;
    if (!format) {
      converted = error_message(fmt::format("pixel format {} has no mono8 conversion", to_string(h.format)));
    } else if (*format == SourceFormat::mono8) {
      // Kept exactly as the camera delivered it, row padding included.
      frame_.width = static_cast<int>(h.width);
      frame_.height = static_cast<int>(h.height);
      frame_.stride = static_cast<int>(h.stride);
      frame_.pixels.resize(record->pixels.size());
      if (!record->pixels.empty())
        std::memcpy(frame_.pixels.data(), record->pixels.data(), record->pixels.size());
    } else {
      const SourceImage image{
          *format,
          static_cast<int>(h.width),
          static_cast<int>(h.height),
          h.stride,
          {reinterpret_cast<const std::uint8_t*>(record->pixels.data()), record->pixels.size()}};
      converted = converter_.convert(image, frame_);
    }
    if (!converted) {
      ++counters_.conversion_errors;
      spdlog::warn("camera replay: frame {} skipped: {}", h.sequence, converted.error_text());
      continue;
    }
    frame_.seq = h.sequence;
    frame_.host_ns = h.exposure_ns + offset_ns_;
    frame_.received_ns = h.received_ns + offset_ns_;
    ++counters_.frames;
    return &frame_;
  }
  return nullptr;
}

std::uint64_t CameraReplay::run(double speed, const std::function<void(const Frame&)>& on_frame,
                                const std::function<bool()>& keep_going) {
  auto clock = ReplayClock::create(speed);
  if (!clock) {
    spdlog::error("camera replay: {}", clock.error().message);
    return 0;
  }
  std::uint64_t delivered = 0;
  while (keep_going()) {
    const Frame* frame = next_frame();
    if (frame == nullptr) break;
    clock->wait_until_due(frame->received_ns);
    on_frame(*frame);
    ++delivered;
  }
  return delivered;
}

}  // namespace ugvwatch::replay
