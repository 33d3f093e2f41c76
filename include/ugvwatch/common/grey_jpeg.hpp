// Grey (8-bit, one channel) JPEG in and out, on libjpeg-turbo directly: the MJPEG cameras' frames
// and the view's debug images are the daemon's only image-codec needs, and OpenCV's image-codec
// library would load a hundred more shared libraries into every ugvwatchd start
// (docs/benchmarks.md, "A cycle on two cores").
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "ugvwatch/common/result.hpp"

namespace ugvwatch {

struct ImageSize {
  int width = 0;
  int height = 0;
  friend bool operator==(const ImageSize&, const ImageSize&) = default;
};

// Decodes `jpeg` to grey (a colour JPEG gives its luma, as libjpeg computes it) into `out`,
// `stride` bytes from row to row, when its size is `expected`; otherwise, or when libjpeg cannot
// decode it, an error that says why (its size, or libjpeg's own reason). Data that ends early or
// is corrupt part-way is an error too, not a half-grey picture.
[[nodiscard]] Status decode_grey_jpeg(std::span<const std::uint8_t> jpeg, ImageSize expected,
                                      std::uint8_t* out, std::size_t stride);

// Encodes a grey image (`stride` bytes from row to row) as a baseline JPEG of `quality` 1-100.
[[nodiscard]] Result<std::vector<std::uint8_t>> encode_grey_jpeg(const std::uint8_t* pixels, ImageSize size,
                                                                 std::size_t stride, int quality);

}  // namespace ugvwatch
