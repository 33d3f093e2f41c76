// The V4L2 backend on a real capture device, where there is one. Without hardware, the vivid test
// driver is tried once (root only); if no device appears the test says so and passes.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

#include "camera/frame_log.hpp"
#include "support/wait_for.hpp"
#include "ugvwatch/camera/camera.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

std::string first_video_device() {
  for (int i = 0; i < 64; ++i) {
    const std::string path = "/dev/video" + std::to_string(i);
    std::error_code ec;
    if (std::filesystem::exists(path, ec)) return path;
  }
  return {};
}

}  // namespace

TEST_CASE("camera: v4l2 streams from a capture device when there is one", "[camera][v4l2]") {
  std::string device = first_video_device();
  if (device.empty() && ::geteuid() == 0) {
    // The vivid module emulates capture devices; in a container it usually cannot be loaded.
    if (std::system("modprobe vivid >/dev/null 2>&1") == 0) {
      testing::wait_for([&] { return !(device = first_video_device()).empty(); }, 5s);
    }
  }
  if (device.empty()) {
    WARN("skipped: no /dev/video* device here and the vivid module could not be loaded");
    return;
  }
  camera::CameraOptions settings;
  settings.backend = camera::BackendKind::v4l2;
  settings.id = device;
  settings.width = 640;
  settings.height = 480;
  settings.fps = 30.0;
  testing::FrameLog log;
  auto made = camera::make_camera(settings, log.callbacks());
  REQUIRE(made.ok());
  (*made)->start();
  const bool streamed = testing::wait_for([&] { return log.frame_count() >= 10; }, 20s);
  (*made)->stop();
  INFO("last state reason: " << log.last_reason());
  REQUIRE(streamed);
  const auto frames = log.frames();
  for (std::size_t i = 1; i < frames.size(); ++i) {
    CHECK(frames[i].seq > frames[i - 1].seq);
    CHECK(frames[i].host_ns > frames[i - 1].host_ns);
    CHECK(frames[i].width > 0);
    CHECK(frames[i].pixels.size() == static_cast<std::size_t>(frames[i].stride * frames[i].height));
  }
}
