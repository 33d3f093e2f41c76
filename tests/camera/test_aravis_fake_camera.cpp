// The Aravis backend for real: GigE Vision over loopback against Aravis' own fake camera
// (arv-fake-gv-camera-0.8, package aravis-tools), run as a child process that the test kills and
// restarts.
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "aravis/gvcp_probe.hpp"
#include "camera/fake_gige_camera.hpp"
#include "camera/frame_log.hpp"
#include "support/child_process.hpp"
#include "support/wait_for.hpp"
#include "ugvwatch/camera/camera.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
using testing::fake_camera_usable;
using testing::gvcp_answers;
using testing::kFakeCamera;

namespace {

// Frames in order: seq and both stamps strictly increasing, exposure before arrival.
void check_ordered(const std::vector<Frame>& frames) {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    CHECK(frames[i].host_ns < frames[i].received_ns);
    CHECK(frames[i].width == 320);
    CHECK(frames[i].height == 240);
    CHECK(frames[i].pixels.size() == 320u * 240u);
    if (i == 0) continue;
    CHECK(frames[i].seq > frames[i - 1].seq);
    CHECK(frames[i].host_ns > frames[i - 1].host_ns);
    CHECK(frames[i].received_ns > frames[i - 1].received_ns);
  }
}

}  // namespace

TEST_CASE("camera: aravis streams from the fake GigE camera, notices it die and recovers",
          "[camera][aravis]") {
  if (!fake_camera_usable()) return;
  const std::vector<std::string> command{kFakeCamera, "-i", "127.0.0.1"};
  auto fake = std::make_unique<testing::ChildProcess>(command, testing::ChildProcess::Output::discard);
  REQUIRE(fake->started());
  REQUIRE(testing::wait_for([] { return gvcp_answers(); }, 10s));

  camera::CameraOptions settings;
  settings.backend = camera::BackendKind::aravis;
  settings.id = "127.0.0.1";
  settings.width = 320;
  settings.height = 240;
  settings.fps = 25.0;
  settings.pixel_format = camera::PixelFormat::mono8;
  settings.stale_timeout_ms = 300;
  camera::CameraTiming timing;
  timing.lost_after = 1000ms;
  timing.backoff_min = 100ms;
  timing.backoff_max = 500ms;
  testing::FrameLog log;
  auto made = camera::make_camera(settings, log.callbacks(), timing);
  REQUIRE(made.ok());
  auto& cam = **made;
  cam.start();

  REQUIRE(testing::wait_for([&] { return log.frame_count() >= 10; }, 20s));
  CHECK(log.reported(SensorState::ok));
  check_ordered(log.frames());

  // The camera dies: the driver reports it down within a bounded time, and keeps trying.
  fake->kill();
  REQUIRE(testing::wait_for([&] { return cam.state() == SensorState::down; }, 15s));
  CHECK_THAT(log.last_reason(), Catch::Contains("aravis"));
  const auto failures = cam.counters().open_failures;
  REQUIRE(testing::wait_for([&] { return cam.counters().open_failures > failures; }, 15s));
  CHECK_THAT(log.last_reason(), Catch::StartsWith("aravis: no camera '127.0.0.1' found"));

  // It comes back: the driver finds it again by itself and frames flow.
  const auto before = log.frame_count();
  const auto reports_before = log.report_count();
  fake = std::make_unique<testing::ChildProcess>(command, testing::ChildProcess::Output::discard);
  REQUIRE(fake->started());
  REQUIRE(testing::wait_for([&] { return log.frame_count() >= before + 10; }, 30s));
  CHECK(log.reported(SensorState::ok, reports_before));
  CHECK(cam.counters().reconnects >= 1);
  cam.stop();
  fake->kill();

  const auto frames = log.frames();
  check_ordered(frames);  // seq and stamps keep increasing across the reconnection
  CHECK(cam.counters().frames == frames.size());
  CHECK(cam.counters().conversion_errors == 0);
}

TEST_CASE("camera: a frame callback that throws leaves the aravis driver down with the reason and it streams again",
          "[camera][aravis][fault]") {
  if (!fake_camera_usable()) return;
  testing::ChildProcess fake({kFakeCamera, "-i", "127.0.0.1"}, testing::ChildProcess::Output::discard);
  REQUIRE(fake.started());
  REQUIRE(testing::wait_for([] { return gvcp_answers(); }, 10s));

  camera::CameraOptions settings;
  settings.backend = camera::BackendKind::aravis;
  settings.id = "127.0.0.1";
  settings.width = 320;
  settings.height = 240;
  settings.fps = 25.0;
  settings.stale_timeout_ms = 300;
  camera::CameraTiming timing;
  timing.lost_after = 1000ms;
  timing.backoff_min = 100ms;
  timing.backoff_max = 500ms;
  // The consumer fails once, on the 5th frame, as a daemon's frame callback might (out of memory).
  testing::FrameLog log;
  auto callbacks = log.callbacks();
  std::atomic<int> calls{0};
  callbacks.on_frame = [&, keep = callbacks.on_frame](const Frame& f) {
    if (++calls == 5) throw std::runtime_error("consumer failed on frame 5");
    keep(f);
  };
  auto made = camera::make_camera(settings, std::move(callbacks), timing);
  REQUIRE(made.ok());
  auto& cam = **made;
  cam.start();

  // Before, the exception left the driver thread and std::terminate ended the process.
  REQUIRE(testing::wait_for([&] { return calls >= 5; }, 20s));
  std::size_t failed_at = 0;
  REQUIRE(testing::wait_for(
      [&] {
        const auto states = log.states();
        const auto failed = std::find_if(states.begin(), states.end(), [](const auto& s) {
          return s.first == SensorState::down && s.second == "aravis: driver failed: consumer failed on frame 5";
        });
        failed_at = static_cast<std::size_t>(failed - states.begin());
        return failed != states.end();
      },
      5s));
  // Then it opens the camera again by itself and frames flow.
  REQUIRE(testing::wait_for([&] { return log.frame_count() >= 15; }, 20s));
  CHECK(log.reported(SensorState::ok, failed_at + 1));
  cam.stop();
  fake.kill();
  const auto frames = log.frames();
  check_ordered(frames);
}
