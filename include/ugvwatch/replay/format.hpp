// The vocabulary of the recording format (docs/formats.md describes it byte by byte): stream kinds,
// record types, and the header that keeps a camera frame interpretable without the camera.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "ugvwatch/replay/result.hpp"

namespace ugvwatch::replay {

// The one format version this code writes and the newest it reads.
inline constexpr std::uint16_t kFormatVersion = 1;

// Largest payload a record may carry. It bounds what a corrupt length field can make the reader
// allocate; 256 MiB holds an uncompressed 16-bit 8K frame.
inline constexpr std::uint32_t kMaxPayloadBytes = 256u * 1024u * 1024u;

enum class StreamKind : std::uint16_t { laser = 1, camera = 2 };

// Transport events of the laser connection, stored verbatim so that replay feeds the very same
// decoder and clock estimation as the live socket.
enum class LaserEventType : std::uint8_t {
  received = 1,      // bytes read from the socket; host_ns = when they were read
  sent = 2,          // bytes written to the socket; host_ns = when they were written
  connected = 3,     // payload: the peer address as text
  disconnected = 4,  // payload: the reason as text
};

constexpr bool is_defined(LaserEventType type) {
  return type >= LaserEventType::received && type <= LaserEventType::disconnected;
}

// Record type of a camera frame in camera.rec.
inline constexpr std::uint8_t kFrameRecordType = 0x10;

constexpr std::uint32_t fourcc(char a, char b, char c, char d) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(a)) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b)) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(c)) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(d)) << 24;
}

// Pixel layouts a recording can hold, as V4L2-style FourCC codes so a hex dump names them.
enum class PixelFormat : std::uint32_t {
  mono8 = fourcc('G', 'R', 'E', 'Y'),
  mono16 = fourcc('Y', '1', '6', ' '),  // little-endian 16-bit samples
  bayer_rggb8 = fourcc('R', 'G', 'G', 'B'),
  bayer_bggr8 = fourcc('B', 'A', '8', '1'),
  bayer_gbrg8 = fourcc('G', 'B', 'R', 'G'),
  bayer_grbg8 = fourcc('G', 'R', 'B', 'G'),
  rgb24 = fourcc('R', 'G', 'B', '3'),
  bgr24 = fourcc('B', 'G', 'R', '3'),
  yuyv = fourcc('Y', 'U', 'Y', 'V'),  // 4:2:2, two bytes per pixel
};

// Bytes per pixel of a known format; nullopt for a code this version does not define.
std::optional<std::uint32_t> bytes_per_pixel(PixelFormat format);
std::string_view to_string(PixelFormat format);
std::string_view to_string(StreamKind kind);
std::string_view to_string(LaserEventType type);

// Everything needed to interpret a frame's pixels. The pixels that follow it are `stride` bytes per
// row, `height` rows, rows padded as the driver delivered them.
struct FrameHeader {
  std::uint64_t sequence = 0;    // the camera driver's frame counter
  std::int64_t exposure_ns = 0;  // CLOCK_REALTIME of the exposure, as stamped by the driver
  // CLOCK_REALTIME when the driver had the whole frame. It is the record's timestamp, so that replay
  // interleaves frames and laser bytes in the order in which they reached the host.
  std::int64_t received_ns = 0;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  PixelFormat format = PixelFormat::mono8;
  std::uint32_t stride = 0;  // bytes per row, >= width * bytes_per_pixel

  friend bool operator==(const FrameHeader&, const FrameHeader&) = default;
};

// Whether `header` describes `pixel_bytes` bytes of pixels; the error says why not (unknown
// format, stride too small, size mismatch).
Status check_frame_header(const FrameHeader& header, std::uint64_t pixel_bytes);

}  // namespace ugvwatch::replay
