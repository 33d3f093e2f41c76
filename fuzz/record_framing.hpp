// The byte framing of recording stream files (docs/formats.md), written again from the document
// for the harness and its seeds, so that they do not share the reader's own definitions.
#pragma once

#include <zlib.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace ugvwatch::fuzz::framing {

inline constexpr std::size_t kFileHeaderSize = 16;
inline constexpr std::size_t kRecordHeaderSize = 20;
inline constexpr std::size_t kRecordOverhead = 24;
inline constexpr std::size_t kFramePayloadHeaderSize = 32;
inline constexpr std::uint32_t kSyncWord = 0x9AEC52C5u;
inline constexpr std::uint32_t kMaxPayload = 256u * 1024u * 1024u;

inline std::uint32_t load_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
inline void store_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put_le(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
inline std::uint32_t crc32_of(const std::uint8_t* p, std::size_t n) {
  return static_cast<std::uint32_t>(::crc32(0, p, static_cast<uInt>(n)));
}

// Magic, version 1, the stream kind (1 laser, 2 camera), CRC-32 of the first 12 bytes.
inline std::vector<std::uint8_t> file_header(std::uint16_t kind) {
  std::vector<std::uint8_t> header = {'U', 'G', 'V', 'W', 'R', 'E', 'C', 0};
  put_le(header, 1, 2);
  put_le(header, kind, 2);
  put_le(header, crc32_of(header.data(), header.size()), 4);
  return header;
}

// Sync word, type, zero flags and reserved bits, host_ns, length, payload, CRC-32 of all before it.
inline void append_record(std::vector<std::uint8_t>& out, std::uint8_t type, std::int64_t host_ns,
                          std::span<const std::uint8_t> payload) {
  const auto start = out.size();
  put_le(out, kSyncWord, 4);
  out.push_back(type);
  put_le(out, 0, 3);
  put_le(out, static_cast<std::uint64_t>(host_ns), 8);
  put_le(out, payload.size(), 4);
  out.insert(out.end(), payload.begin(), payload.end());
  put_le(out, crc32_of(out.data() + start, out.size() - start), 4);
}

inline void append_record(std::vector<std::uint8_t>& out, std::uint8_t type, std::int64_t host_ns,
                          std::string_view text) {
  append_record(out, type, host_ns, {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
}

}  // namespace ugvwatch::fuzz::framing
