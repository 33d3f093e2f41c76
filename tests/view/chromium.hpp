// Headless Chromium for the view's browser tests: where it is, how it is run, and the page's state
// as read back from the DOM it dumps (docs/view.md, "The page").
#pragma once

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "support/child_process.hpp"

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

// The DOM of `url` as the page leaves it, from one headless run (`extra` flags added, e.g. a
// screenshot); the exit status too, which a test requires to be 0.
struct DumpedDom {
  int exit_status = -1;
  std::string dom;
};
inline DumpedDom dump_dom(const std::filesystem::path& chromium, const std::filesystem::path& profile,
                          const std::string& url, const std::vector<std::string>& extra = {}) {
  auto args = chromium_args(chromium, profile);
  args.insert(args.end(), extra.begin(), extra.end());
  args.push_back("--dump-dom");
  args.push_back(url);
  ChildProcess run(args);
  const int status = run.finish(std::chrono::seconds(60));
  return {status, run.out()};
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
