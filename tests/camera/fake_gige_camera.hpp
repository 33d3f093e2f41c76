// Aravis' fake GigE camera (`arv-fake-gv-camera-0.8`, Debian package aravis-tools) on the loopback,
// for the tests of the Aravis backend: whether it can be run here, and whether it answers.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>

#include "aravis/gvcp_probe.hpp"

namespace ugvwatch::testing {

inline constexpr const char* kFakeCamera = "arv-fake-gv-camera-0.8";

inline bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const auto end = std::min(dirs.find(':', start), dirs.size());
    std::error_code ec;
    if (std::filesystem::exists(std::filesystem::path(dirs.substr(start, end - start)) / program, ec)) return true;
    start = end + 1;
  }
  return false;
}

// Whether a GigE Vision device answers on 127.0.0.1's GVCP port.
inline bool gvcp_answers() {
  std::atomic<bool> never{false};
  return camera::probe_gvcp("127.0.0.1", std::chrono::milliseconds(300), never).ok();
}

// Whether a fake camera can be started here: installed, and the loopback's GVCP port free. Says why
// not, for the test's output.
inline bool fake_camera_usable() {
  if (!on_path(kFakeCamera)) {
    WARN("skipped: " << kFakeCamera << " is not installed (Debian package aravis-tools)");
    return false;
  }
  if (gvcp_answers()) {
    WARN("skipped: a GigE Vision device already answers on 127.0.0.1:3956; this test needs the address to itself");
    return false;
  }
  return true;
}

}  // namespace ugvwatch::testing
