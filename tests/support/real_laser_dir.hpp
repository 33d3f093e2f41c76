// Where the tests find the real laser recordings (docs/evaluation.md): $UGVWATCH_REAL_LASER_DIR,
// else the shared data folder beside the checkout. Tests that need them skip when neither exists.
#pragma once

#include <filesystem>
#include <optional>

#include "ugvwatch/evaluation/real_scans.hpp"

namespace ugvwatch::testing {

inline std::optional<std::filesystem::path> real_laser_test_dir() {
  return evaluation::real_laser_dir(std::filesystem::path(UGVWATCH_SOURCE_DIR) / ".." / "shared" / "data" /
                                    "real-laser");
}

}  // namespace ugvwatch::testing
