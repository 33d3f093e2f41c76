// Headless Chromium for the view's browser tests: where it is, how it is run, and the page's state
// as read back from the DOM it dumps (docs/view.md, "The page").
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <regex>
#include <string>
#include <vector>

namespace ugvwatch::testing {

inline std::optional<std::filesystem::path> find_chromium() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const auto end = std::min(dirs.find(':', start), dirs.size());
    for (const auto* name : {"chromium", "chromium-browser"}) {
      const auto candidate = std::filesystem::path(dirs.substr(start, end - start)) / name;
      std::error_code ec;
      if (std::filesystem::is_regular_file(candidate, ec) && access(candidate.c_str(), X_OK) == 0)
        return candidate;
    }
    start = end + 1;
  }
  return std::nullopt;
}

inline std::vector<std::string> chromium_args(const std::filesystem::path& chromium,
                                              const std::filesystem::path& profile) {
  return {chromium.string(),
          "--headless",
          "--no-sandbox",
          "--disable-gpu",
          "--no-first-run",
          "--disable-extensions",
          "--user-data-dir=" + profile.string(),
          "--virtual-time-budget=3000"};
}

inline std::optional<long> body_attribute(const std::string& dom, const std::string& name) {
  const std::regex body_tag("<body[^>]*>");
  std::smatch tag;
  if (!std::regex_search(dom, tag, body_tag)) return std::nullopt;
  const std::regex attribute(name + "=\"([0-9]+)\"");
  std::smatch value;
  const std::string t = tag.str();
  if (!std::regex_search(t, value, attribute)) return std::nullopt;
  return std::stol(value[1].str());
}
}  // namespace ugvwatch::testing
