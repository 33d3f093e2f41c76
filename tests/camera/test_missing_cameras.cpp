// Cameras that are not there, and settings that can never work: clear errors naming the backend
// and the id, state "down", and retries for ever.
#include <catch2/catch.hpp>

#include "camera/frame_log.hpp"
#include "support/wait_for.hpp"
#include "ugvwatch/camera/camera.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

camera::CameraOptions settings_for(camera::BackendKind backend, std::string id) {
  camera::CameraOptions s;
  s.backend = backend;
  s.id = std::move(id);
  return s;
}

camera::CameraTiming fast_retries() {
  camera::CameraTiming t;
  t.backoff_min = 20ms;
  t.backoff_max = 100ms;
  return t;
}

// Starts the camera, waits for several failed opens, and returns the reason of the last "down".
std::string reason_while_missing(const camera::CameraOptions& settings) {
  testing::FrameLog log;
  auto made = camera::make_camera(settings, log.callbacks(), fast_retries());
  REQUIRE(made.ok());
  REQUIRE(*made);
  (*made)->start();
  REQUIRE(testing::wait_for([&] { return (*made)->counters().open_failures >= 3; }, 30s));
  CHECK((*made)->state() == SensorState::down);
  CHECK(log.frame_count() == 0);
  const std::string reason = log.last_reason();
  (*made)->stop();
  CHECK((*made)->state() == SensorState::down);
  for (const auto& [state, why] : log.states()) CHECK(state == SensorState::down);
  return reason;
}

}  // namespace

TEST_CASE("camera: backend none makes no camera and no error", "[camera][factory]") {
  auto made = camera::make_camera(settings_for(camera::BackendKind::none, ""), {});
  CHECK(made.ok());
  CHECK(*made == nullptr);
}

TEST_CASE("camera: settings that can never work are refused with the reason", "[camera][factory]") {
  auto replay = camera::make_camera(settings_for(camera::BackendKind::replay, ""), {});
  REQUIRE_FALSE(replay.ok());
  CHECK_THAT(replay.error_text(), Catch::Contains("replay"));

  auto guid = camera::make_camera(settings_for(camera::BackendKind::dc1394, "firefly"), {});
  REQUIRE_FALSE(guid.ok());
  CHECK_THAT(guid.error_text(), Catch::Contains("dc1394: camera id 'firefly' is not a GUID"));

  auto path = camera::make_camera(settings_for(camera::BackendKind::v4l2, "video0"), {});
  REQUIRE_FALSE(path.ok());
  CHECK_THAT(path.error_text(), Catch::Contains("v4l2: camera id 'video0' is not a device path"));

  auto size = settings_for(camera::BackendKind::aravis, "");
  size.width = 0;
  auto bad_size = camera::make_camera(size, {});
  REQUIRE_FALSE(bad_size.ok());
  CHECK_THAT(bad_size.error_text(), Catch::Contains("0x480"));
}

TEST_CASE("camera: dc1394 without the camera reports it down and keeps looking", "[camera][dc1394]") {
  // No IIDC camera here (no /dev/fw*, no IIDC USB device): libdc1394 finds an empty bus.
  const auto reason = reason_while_missing(settings_for(camera::BackendKind::dc1394, "00b09d0100a1b2c3"));
  CHECK_THAT(reason, Catch::StartsWith("dc1394: no camera '00b09d0100a1b2c3' found"));
  const auto any = reason_while_missing(settings_for(camera::BackendKind::dc1394, ""));
  CHECK_THAT(any, Catch::StartsWith("dc1394: no camera found"));
}

TEST_CASE("camera: v4l2 without the device reports it down and keeps looking", "[camera][v4l2]") {
  const auto reason =
      reason_while_missing(settings_for(camera::BackendKind::v4l2, "/dev/video-ugvwatch-absent"));
  CHECK_THAT(reason, Catch::StartsWith("v4l2: no camera '/dev/video-ugvwatch-absent' found"));
}

TEST_CASE("camera: aravis without the camera reports it down and keeps looking", "[camera][aravis]") {
  // 127.0.0.2 is loopback too, but no fake camera listens there (they bind 127.0.0.1).
  const auto by_address = reason_while_missing(settings_for(camera::BackendKind::aravis, "127.0.0.2"));
  CHECK_THAT(by_address, Catch::StartsWith("aravis: no camera '127.0.0.2' found"));
  const auto by_name =
      reason_while_missing(settings_for(camera::BackendKind::aravis, "Nobody-Nothing-0000"));
  CHECK_THAT(by_name, Catch::StartsWith("aravis: no camera 'Nobody-Nothing-0000' found"));
}
