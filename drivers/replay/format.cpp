#include "ugvwatch/replay/format.hpp"

#include <fmt/format.h>

namespace ugvwatch::replay {

std::optional<std::uint32_t> bytes_per_pixel(PixelFormat format) {
  switch (format) {
    case PixelFormat::mono8:
    case PixelFormat::bayer_rggb8:
    case PixelFormat::bayer_bggr8:
    case PixelFormat::bayer_gbrg8:
    case PixelFormat::bayer_grbg8:
      return 1;
    case PixelFormat::mono16:
    case PixelFormat::yuyv:
      return 2;
    case PixelFormat::rgb24:
    case PixelFormat::bgr24:
      return 3;
  }
  return std::nullopt;
}

std::string_view to_string(PixelFormat format) {
  switch (format) {
    case PixelFormat::mono8:
      return "mono8";
    case PixelFormat::mono16:
      return "mono16";
    case PixelFormat::bayer_rggb8:
      return "bayer_rggb8";
    case PixelFormat::bayer_bggr8:
      return "bayer_bggr8";
    case PixelFormat::bayer_gbrg8:
      return "bayer_gbrg8";
    case PixelFormat::bayer_grbg8:
      return "bayer_grbg8";
    case PixelFormat::rgb24:
      return "rgb24";
    case PixelFormat::bgr24:
      return "bgr24";
    case PixelFormat::yuyv:
      return "yuyv";
  }
  return "unknown";
}

std::string_view to_string(StreamKind kind) {
  switch (kind) {
    case StreamKind::laser:
      return "laser";
    case StreamKind::camera:
      return "camera";
  }
  return "unknown";
}

std::string_view to_string(LaserEventType type) {
  switch (type) {
    case LaserEventType::received:
      return "received";
    case LaserEventType::sent:
      return "sent";
    case LaserEventType::connected:
      return "connected";
    case LaserEventType::disconnected:
      return "disconnected";
  }
  return "unknown";
}

Status check_frame_header(const FrameHeader& header, std::uint64_t pixel_bytes) {
  const auto bpp = bytes_per_pixel(header.format);
  if (!bpp) {
    return Error{fmt::format("unknown pixel format 0x{:08x}", static_cast<std::uint32_t>(header.format))};
  }
  if (header.width == 0 || header.height == 0) {
    return Error{fmt::format("empty frame size {}x{}", header.width, header.height)};
  }
  const std::uint64_t min_stride = std::uint64_t{header.width} * *bpp;
  if (header.stride < min_stride) {
    return Error{fmt::format("stride {} is less than width {} x {} bytes per pixel ({}) = {}", header.stride,
                             header.width, *bpp, to_string(header.format), min_stride)};
  }
  const std::uint64_t expected = std::uint64_t{header.stride} * header.height;
  if (pixel_bytes != expected) {
    return Error{fmt::format("{} pixel bytes given, but stride {} x height {} = {}", pixel_bytes,
                             header.stride, header.height, expected)};
  }
  return {};
}

}  // namespace ugvwatch::replay
