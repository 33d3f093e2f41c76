// Where the daemon's model files are: the path the configuration names, or, when it names none,
// the installed model, looked for where a user expects it (docs/configuration.md, [laser_model]):
//   1. <directory of the executable>/../share/ugvwatch/<file>: the build tree (build/bin/ugvwatchd
//      finds build/share/ugvwatch/) and any install prefix, wherever it was moved;
//   2. <install prefix>/share/ugvwatch/<file>, as configured at build time.
#pragma once

#include <filesystem>
#include <span>
#include <optional>
#include <string>
#include <vector>

namespace ugvwatch::wiring {

struct ModelSearch {
  std::optional<std::filesystem::path> found;
  std::vector<std::filesystem::path> tried;  // in order, including the one found
  // "laser_model.path: <what is wrong>; tried: a, b" when nothing was found.
  [[nodiscard]] std::string error(std::string_view key) const;
};

// A configured path is used as it is (and reported missing if it is); unset, the places above.
[[nodiscard]] ModelSearch locate_model(const std::optional<std::string>& configured,
                                       std::string_view file_name);

// The laser model of a configuration: file_name "laser-model.txt".
[[nodiscard]] ModelSearch locate_laser_model(const std::optional<std::string>& configured);

// A short digest of a file's bytes (CRC-32, 8 hex digits), so that the log and the heartbeat tell
// which model a daemon runs; empty when the file cannot be read.
[[nodiscard]] std::string file_digest(const std::filesystem::path& path);
// The same over the files one after the other: an ensemble model and its members, so that the
// digest changes when any of them does.
[[nodiscard]] std::string files_digest(std::span<const std::filesystem::path> paths);

}  // namespace ugvwatch::wiring
