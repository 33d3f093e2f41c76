#include "ugvwatch/camera/mono8_converter.hpp"

#include <fmt/format.h>

#include <cstring>
#include <opencv2/imgproc.hpp>

#include "ugvwatch/common/grey_jpeg.hpp"

namespace ugvwatch::camera {

std::string_view to_string(SourceFormat format) {
  switch (format) {
    case SourceFormat::mono8:
      return "mono8";
    case SourceFormat::mono16_le:
      return "mono16 (little-endian)";
    case SourceFormat::mono16_be:
      return "mono16 (big-endian)";
    case SourceFormat::yuyv:
      return "YUYV";
    case SourceFormat::uyvy:
      return "UYVY";
    case SourceFormat::mjpeg:
      return "MJPEG";
    case SourceFormat::bayer_rggb8:
      return "Bayer RGGB8";
    case SourceFormat::bayer_grbg8:
      return "Bayer GRBG8";
    case SourceFormat::bayer_gbrg8:
      return "Bayer GBRG8";
    case SourceFormat::bayer_bggr8:
      return "Bayer BGGR8";
    case SourceFormat::rgb8:
      return "RGB8";
    case SourceFormat::bgr8:
      return "BGR8";
  }
  return "unknown";
}

std::optional<std::size_t> bytes_per_pixel(SourceFormat format) {
  switch (format) {
    case SourceFormat::mono8:
    case SourceFormat::bayer_rggb8:
    case SourceFormat::bayer_grbg8:
    case SourceFormat::bayer_gbrg8:
    case SourceFormat::bayer_bggr8:
      return 1;
    case SourceFormat::mono16_le:
    case SourceFormat::mono16_be:
    case SourceFormat::yuyv:
    case SourceFormat::uyvy:
      return 2;
    case SourceFormat::rgb8:
    case SourceFormat::bgr8:
      return 3;
    case SourceFormat::mjpeg:
      return std::nullopt;
  }
  return std::nullopt;
}

namespace {

// OpenCV names a Bayer pattern by the second row's second and third pixels, so each GenICam/V4L2
// name maps to the "opposite" OpenCV code.
int opencv_bayer_code(SourceFormat format) {
  switch (format) {
    case SourceFormat::bayer_rggb8:
      return cv::COLOR_BayerBG2GRAY;
    case SourceFormat::bayer_bggr8:
      return cv::COLOR_BayerRG2GRAY;
    case SourceFormat::bayer_grbg8:
      return cv::COLOR_BayerGB2GRAY;
    case SourceFormat::bayer_gbrg8:
      return cv::COLOR_BayerGR2GRAY;
    default:
      return -1;
  }
}

// Keeps byte `offset` of every `step` bytes of each row: the Y samples of YUYV/UYVY, the high byte
// of 16-bit samples.
void take_every(const SourceImage& in, std::size_t step, std::size_t offset, Frame& out) {
  for (int y = 0; y < in.height; ++y) {
    const std::uint8_t* src = in.bytes.data() + static_cast<std::size_t>(y) * in.stride + offset;
    std::uint8_t* dst =
        out.pixels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(out.stride);
    for (int x = 0; x < in.width; ++x) dst[x] = src[static_cast<std::size_t>(x) * step];
  }
}

}  // namespace

Status Mono8Converter::convert(const SourceImage& in, Frame& out) {
  if (in.width <= 0 || in.height <= 0) {
    return error_message(fmt::format("{} frame of size {}x{}: width and height must be positive",
                                     to_string(in.format), in.width, in.height));
  }
  const auto width = static_cast<std::size_t>(in.width);
  const auto height = static_cast<std::size_t>(in.height);
  out.width = in.width;
  out.height = in.height;
  out.stride = in.width;
  out.pixels.resize(width * height);

  if (in.format == SourceFormat::mjpeg) {
    if (in.bytes.empty()) return error_message(std::string("MJPEG frame with no data"));
    // Straight into the frame: a JPEG that fails part-way is an error, so no half-decoded
    // picture is passed on as the new one.
    const auto decoded = decode_grey_jpeg(in.bytes, {in.width, in.height}, out.pixels.data(), width);
    if (!decoded.ok()) {
      return error_message(fmt::format("MJPEG frame of {} bytes could not be decoded: {}", in.bytes.size(),
                                       decoded.error_text()));
    }
    return {};
  }

  const std::size_t bpp = *bytes_per_pixel(in.format);
  const std::size_t row_bytes = width * bpp;
  if (in.stride < row_bytes) {
    return error_message(fmt::format("{} frame {}x{}: stride {} is less than width x {} bytes per pixel = {}",
                                     to_string(in.format), in.width, in.height, in.stride, bpp, row_bytes));
  }
  const std::size_t needed = in.stride * (height - 1) + row_bytes;
  if (in.bytes.size() < needed) {
    return error_message(fmt::format("{} frame {}x{} with stride {} needs {} bytes, got {}",
                                     to_string(in.format), in.width, in.height, in.stride, needed,
                                     in.bytes.size()));
  }
  if ((in.format == SourceFormat::yuyv || in.format == SourceFormat::uyvy) && in.width % 2 != 0) {
    return error_message(fmt::format("{} frame of odd width {}: 4:2:2 pairs need an even width",
                                     to_string(in.format), in.width));
  }

  auto* src = const_cast<std::uint8_t*>(in.bytes.data());
  cv::Mat dst(in.height, in.width, CV_8UC1, out.pixels.data(), width);
  switch (in.format) {
    case SourceFormat::mono8:
      for (std::size_t y = 0; y < height; ++y)
        std::memcpy(out.pixels.data() + y * width, src + y * in.stride, width);
      break;
    case SourceFormat::mono16_le:
      take_every(in, 2, 1, out);
      break;
    case SourceFormat::mono16_be:
      take_every(in, 2, 0, out);
      break;
    case SourceFormat::yuyv:
      take_every(in, 2, 0, out);
      break;
    case SourceFormat::uyvy:
      take_every(in, 2, 1, out);
      break;
    case SourceFormat::bayer_rggb8:
    case SourceFormat::bayer_grbg8:
    case SourceFormat::bayer_gbrg8:
    case SourceFormat::bayer_bggr8: {
      if (in.width < 2 || in.height < 2) {
        return error_message(fmt::format("{} frame {}x{}: demosaicing needs at least 2x2 pixels",
                                         to_string(in.format), in.width, in.height));
      }
      const cv::Mat raw(in.height, in.width, CV_8UC1, src, in.stride);
      cv::cvtColor(raw, dst, opencv_bayer_code(in.format));
      break;
    }
    case SourceFormat::rgb8:
    case SourceFormat::bgr8: {
      const cv::Mat colour(in.height, in.width, CV_8UC3, src, in.stride);
      cv::cvtColor(colour, dst, in.format == SourceFormat::rgb8 ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
      break;
    }
    case SourceFormat::mjpeg:
      break;  // handled above
  }
  // cvtColor writes in place as long as dst keeps its size and type; had it reallocated, the frame
  // would silently keep old pixels.
  if (dst.data != out.pixels.data())
    return error_message(std::string("internal error: conversion did not write into the frame"));
  return {};
}

}  // namespace ugvwatch::camera
