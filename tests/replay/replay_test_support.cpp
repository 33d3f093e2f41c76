#include "replay_test_support.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace ugvwatch::replay::testing {

namespace fs = std::filesystem;

Manifest test_manifest(std::string node, std::int64_t created_ns) {
  Manifest manifest;
  manifest.node = std::move(node);
  manifest.created_ns = created_ns;
  return manifest;
}

RecordingOptions streams(bool laser, bool camera, std::chrono::nanoseconds sync_interval) {
  RecordingOptions options;
  options.laser = laser;
  options.camera = camera;
  options.sync_interval = sync_interval;
  return options;
}

std::vector<std::byte> bytes_of(std::string_view text) {
  std::vector<std::byte> out(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) out[i] = static_cast<std::byte>(text[i]);
  return out;
}

std::string text_of(std::span<const std::byte> bytes) {
  std::string out(bytes.size(), '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) out[i] = static_cast<char>(bytes[i]);
  return out;
}

std::vector<std::byte> pattern_bytes(std::size_t size, std::uint64_t seed) {
  std::vector<std::byte> out(size);
  std::uint64_t state = seed * 0x9E3779B97F4A7C15ull + 1;
  for (auto& b : out) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    b = static_cast<std::byte>(state >> 56);
  }
  return out;
}

bool same_bytes(std::span<const std::byte> a, std::span<const std::byte> b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end());
}

std::vector<std::byte> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  const std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> out(chars.size());
  for (std::size_t i = 0; i < chars.size(); ++i) out[i] = static_cast<std::byte>(chars[i]);
  return out;
}

void write_file(const fs::path& path, std::span<const std::byte> bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void copy_recording(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  for (const auto& entry : fs::directory_iterator(from)) {
    fs::copy_file(entry.path(), to / entry.path().filename(), fs::copy_options::overwrite_existing);
  }
}

std::uint32_t reference_crc32(std::span<const std::byte> bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const auto b : bytes) {
    crc ^= std::to_integer<std::uint32_t>(b);
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
  }
  return crc ^ 0xFFFFFFFFu;
}

void put_u16(std::vector<std::byte>& out, std::uint16_t value) {
  for (int i = 0; i < 2; ++i) out.push_back(static_cast<std::byte>((value >> (8 * i)) & 0xFFu));
}
void put_u32(std::vector<std::byte>& out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::byte>((value >> (8 * i)) & 0xFFu));
}
void put_u64(std::vector<std::byte>& out, std::uint64_t value) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::byte>((value >> (8 * i)) & 0xFFu));
}

std::vector<std::byte> spec_file_header(std::uint16_t version, std::uint16_t kind) {
  std::vector<std::byte> out = bytes_of(std::string_view("UGVWREC\0", 8));
  put_u16(out, version);
  put_u16(out, kind);
  put_u32(out, reference_crc32(out));
  return out;
}

std::vector<std::byte> spec_record(std::uint8_t type, std::uint8_t flags, std::uint16_t reserved,
                                   std::int64_t host_ns, std::span<const std::byte> payload) {
  std::vector<std::byte> out = {std::byte{0xC5}, std::byte{0x52}, std::byte{0xEC}, std::byte{0x9A}};
  out.push_back(static_cast<std::byte>(type));
  out.push_back(static_cast<std::byte>(flags));
  put_u16(out, reserved);
  put_u64(out, static_cast<std::uint64_t>(host_ns));
  put_u32(out, static_cast<std::uint32_t>(payload.size()));
  out.insert(out.end(), payload.begin(), payload.end());
  put_u32(out, reference_crc32(out));
  return out;
}

}  // namespace ugvwatch::replay::testing
