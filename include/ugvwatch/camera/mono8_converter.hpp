// Turns whatever a camera delivers into the mono8 frames the pipeline works on (HOG runs on
// intensity). One converter per driver thread: it keeps its scratch buffers between frames, and
// writes into the frame's own pixel buffer, so that after the first frame of a size nothing is
// allocated (except by the JPEG decoder for MJPEG).
#pragma once

#include <cstddef>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "ugvwatch/common/result.hpp"
#include "ugvwatch/frame.hpp"

namespace ugvwatch::camera {

enum class SourceFormat {
  mono8,        // GREY, Y8, Mono8: copied
  mono16_le,    // Y16, Mono16 (GenICam, V4L2): the high byte is kept (>> 8)
  mono16_be,    // IIDC MONO16 is big-endian
  yuyv,         // 4:2:2, Y0 U Y1 V: the Y samples are kept
  uyvy,         // 4:2:2, U Y0 V Y1 (IIDC YUV422)
  mjpeg,        // one JPEG image per frame, decoded straight to grey
  bayer_rggb8,  // raw colour sensors: demosaiced to grey by OpenCV
  bayer_grbg8,
  bayer_gbrg8,
  bayer_bggr8,
  rgb8,  // packed, 3 bytes per pixel, ITU-R BT.601 luma
  bgr8,
};

std::string_view to_string(SourceFormat format);

// Bytes per pixel of the uncompressed formats; nullopt for MJPEG.
std::optional<std::size_t> bytes_per_pixel(SourceFormat format);

// One image as the device delivered it. For MJPEG `stride` is ignored and `bytes` is the JPEG data;
// width and height are what the stream was configured for and what the image must decode to.
struct SourceImage {
  SourceFormat format = SourceFormat::mono8;
  int width = 0;
  int height = 0;
  std::size_t stride = 0;  // bytes per row
  std::span<const std::uint8_t> bytes;
};

class Mono8Converter {
 public:
  // Writes `in` into out.width/height/stride/pixels (stride = width). On failure the error is a
  // sentence naming what is wrong (size, stride, short buffer, undecodable JPEG) and `out` is
  // unspecified. Seq and stamps of `out` are left alone.
  Status convert(const SourceImage& in, Frame& out);

 private:
};

}  // namespace ugvwatch::camera
