// A configuration file in a temporary directory of its own, removed at the end of the test; rewritten whole
// (write + rename), as a deployment tool replaces it before a SIGHUP.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "support/temp_dir.hpp"

namespace ugvwatch::testing {

struct ConfigFile {
  TempDir dir{"ugvwatch-config"};
  std::filesystem::path path = dir / "ugvwatch.toml";
  explicit ConfigFile(const std::string& text) { write(text); }
  ConfigFile(const ConfigFile&) = delete;
  ConfigFile& operator=(const ConfigFile&) = delete;
  void write(const std::string& text) const {
    const auto tmp = path.string() + ".new";
    std::ofstream(tmp) << text;
    std::filesystem::rename(tmp, path);
  }
};

}  // namespace ugvwatch::testing
