#include "ugvwatch/wiring/model_location.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <system_error>

namespace ugvwatch::wiring {

namespace {

std::optional<std::filesystem::path> executable_directory() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return std::nullopt;
  return exe.parent_path();
}

bool readable_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  return std::ifstream(path, std::ios::binary).good();
}

}  // namespace

std::string ModelSearch::error(std::string_view key) const {
  std::string out(key);
  if (tried.size() == 1) return out + ": " + tried.front().string() + ": cannot open for reading";
  out += ": no model found; tried";
  for (std::size_t i = 0; i < tried.size(); ++i) out += (i == 0 ? " " : ", ") + tried[i].string();
  return out + " (install it, or set " + std::string(key) + ")";
}

ModelSearch locate_model(const std::optional<std::string>& configured, std::string_view file_name) {
  ModelSearch search;
  std::vector<std::filesystem::path> places;
  const auto installed = [&](const std::filesystem::path& name) {
    if (const auto dir = executable_directory())
      places.push_back((*dir / ".." / "share" / "ugvwatch" / name).lexically_normal());
    places.push_back(std::filesystem::path(UGVWATCH_INSTALL_DATADIR) / "ugvwatch" / name);
  };
  if (configured) {
    places.emplace_back(*configured);
    // A bare file name is also looked for among the installed models, so that the shipped
    // alternatives (the cutout networks beside the boosted model) are chosen by name alone.
    const std::filesystem::path name(*configured);
    if (!name.empty() && !name.has_parent_path() && name.filename() == name) installed(name);
  } else {
    installed(std::filesystem::path(file_name));
  }
  for (auto& place : places) {
    if (std::find(search.tried.begin(), search.tried.end(), place) != search.tried.end()) continue;
    search.tried.push_back(place);
    if (readable_file(place)) {
      search.found = place;
      break;
    }
  }
  return search;
}

ModelSearch locate_laser_model(const std::optional<std::string>& configured) {
  return locate_model(configured, "laser-ensemble.txt");
}

std::string file_digest(const std::filesystem::path& path) { return files_digest({&path, 1}); }

std::string files_digest(std::span<const std::filesystem::path> paths) {
  uLong crc = crc32(0L, Z_NULL, 0);
  std::array<char, 1 << 14> buffer{};
  for (const auto& path : paths) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return {};
    while (in) {
      in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      const auto n = in.gcount();
      if (n > 0) crc = crc32(crc, reinterpret_cast<const Bytef*>(buffer.data()), static_cast<uInt>(n));
    }
    if (in.bad()) return {};
  }
  std::array<char, 9> text{};
  std::snprintf(text.data(), text.size(), "%08lx", static_cast<unsigned long>(crc));
  return text.data();
}

}  // namespace ugvwatch::wiring
