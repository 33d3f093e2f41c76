// Helpers shared by the recording tests: raw file surgery, and an encoder
// written from docs/formats.md alone, so that tests compare the library against the spec rather
// than against itself.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "support/temp_dir.hpp"
#include "ugvwatch/replay/manifest.hpp"
#include "ugvwatch/replay/recording_writer.hpp"

namespace ugvwatch::replay::testing {

using ugvwatch::testing::TempDir;

Manifest test_manifest(std::string node = "ugv1", std::int64_t created_ns = 0);
RecordingOptions streams(bool laser, bool camera,
                         std::chrono::nanoseconds sync_interval = std::chrono::seconds(1));

std::vector<std::byte> bytes_of(std::string_view text);
std::string text_of(std::span<const std::byte> bytes);
// Deterministic pseudo-random bytes (a 64-bit LCG), different for each seed.
std::vector<std::byte> pattern_bytes(std::size_t size, std::uint64_t seed);

// Byte-wise equality that Catch reports as true/false instead of printing megabytes on failure.
bool same_bytes(std::span<const std::byte> a, std::span<const std::byte> b);

std::vector<std::byte> read_file(const std::filesystem::path& path);
void write_file(const std::filesystem::path& path, std::span<const std::byte> bytes);
void copy_recording(const std::filesystem::path& from, const std::filesystem::path& to);

// Bitwise CRC-32 (reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF).
std::uint32_t reference_crc32(std::span<const std::byte> bytes);

void put_u16(std::vector<std::byte>& out, std::uint16_t value);
void put_u32(std::vector<std::byte>& out, std::uint32_t value);
void put_u64(std::vector<std::byte>& out, std::uint64_t value);

// A stream file header and a record, byte for byte as docs/formats.md describes them.
std::vector<std::byte> spec_file_header(std::uint16_t version, std::uint16_t kind);
std::vector<std::byte> spec_record(std::uint8_t type, std::uint8_t flags, std::uint16_t reserved,
                                   std::int64_t host_ns, std::span<const std::byte> payload);

}  // namespace ugvwatch::replay::testing
