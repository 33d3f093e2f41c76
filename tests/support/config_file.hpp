// A configuration file in the temporary directory, removed at the end of the test; rewritten whole
// (write + rename), as a deployment tool replaces it before a SIGHUP.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace ugvwatch::testing {

struct ConfigFile {
  std::filesystem::path path;
  explicit ConfigFile(const std::string& text) {
    path = std::filesystem::temp_directory_path() /
           ("ugvwatch-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++) + ".toml");
    write(text);
  }
  ~ConfigFile() { std::filesystem::remove(path); }
  ConfigFile(const ConfigFile&) = delete;
  ConfigFile& operator=(const ConfigFile&) = delete;
  void write(const std::string& text) const {
    const auto tmp = path.string() + ".new";
    std::ofstream(tmp) << text;
    std::filesystem::rename(tmp, path);
  }
  static int& counter() {
    static int n = 0;
    return n;
  }
};

}  // namespace ugvwatch::testing
