#include "ugvwatch/calibration/image_list.hpp"

#include <glob.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <set>

#include "ugvwatch/calibration/error.hpp"

namespace ugvwatch::calibration {
namespace fs = std::filesystem;
namespace {

bool is_glob(const std::string& text) {
  return text.find_first_of("*?[") != std::string::npos;
}

std::vector<fs::path> glob_matches(const std::string& pattern) {
  glob_t result{};
  const int status = ::glob(pattern.c_str(), 0, nullptr, &result);
  std::vector<fs::path> matches;
  if (status == 0) {
    for (std::size_t i = 0; i < result.gl_pathc; ++i) matches.emplace_back(result.gl_pathv[i]);
  }
  ::globfree(&result);
  if (status != 0 && status != GLOB_NOMATCH)
    throw CalibrationError("--images " + pattern + ": the pattern cannot be expanded");
  return matches;
}

std::vector<fs::path> directory_images(const fs::path& dir) {
  std::vector<fs::path> images;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && has_image_extension(entry.path())) images.push_back(entry.path());
  }
  if (ec) throw CalibrationError("--images " + dir.string() + ": cannot list the directory: " + ec.message());
  return images;
}

}  // namespace

bool has_image_extension(const fs::path& path) {
  static constexpr std::array<std::string_view, 9> extensions{".png",  ".jpg", ".jpeg", ".bmp", ".tif",
                                                              ".tiff", ".pgm", ".ppm",  ".pnm"};
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}

std::vector<fs::path> expand_image_arguments(std::span<const std::string> arguments) {
  std::vector<fs::path> images;
  std::set<fs::path> seen;
  for (const auto& argument : arguments) {
    std::vector<fs::path> found;
    std::error_code ec;
    if (fs::is_directory(argument, ec)) {
      found = directory_images(argument);
      if (found.empty())
        throw CalibrationError("--images " + argument + ": the directory holds no image file");
    } else if (fs::exists(argument, ec)) {
      found.emplace_back(argument);
    } else if (is_glob(argument)) {
      for (auto& match : glob_matches(argument)) {
        if (fs::is_regular_file(match, ec) && has_image_extension(match)) found.push_back(std::move(match));
      }
      if (found.empty())
        throw CalibrationError("--images " + argument + ": the pattern matches no image file");
    } else {
      throw CalibrationError("--images " + argument + ": no such file or directory");
    }
    std::sort(found.begin(), found.end());
    for (auto& path : found) {
      auto key = fs::weakly_canonical(path, ec);
      if (ec) key = path;
      if (seen.insert(std::move(key)).second) images.push_back(std::move(path));
    }
  }
  return images;
}

}  // namespace ugvwatch::calibration
