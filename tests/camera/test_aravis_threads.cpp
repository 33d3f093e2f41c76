// The Aravis backend's own threads against Aravis' fake GigE camera (arv-fake-gv-camera-0.8) as a
// child process: what runs on the grab path, and what is left running once the backend is gone.
#include <signal.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

#include "aravis/aravis_backend.hpp"
#include "aravis/gvcp_probe.hpp"
#include "camera/fake_gige_camera.hpp"
#include "support/child_process.hpp"
#include "support/thread_count.hpp"
#include "support/wait_for.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
using testing::fake_camera_usable;
using testing::gvcp_answers;
using testing::kFakeCamera;

namespace {

// No exposure_us: automatic exposure, so the driver follows the exposure the camera reports.
camera::CameraOptions fake_camera_settings() {
  camera::CameraOptions settings;
  settings.backend = camera::BackendKind::aravis;
  settings.id = "127.0.0.1";
  settings.width = 320;
  settings.height = 240;
  settings.fps = 25.0;
  settings.pixel_format = camera::PixelFormat::mono8;
  return settings;
}

std::unique_ptr<camera::OpenCamera> open_camera(camera::CameraBackend& backend) {
  std::atomic<bool> never{false};
  Result<std::unique_ptr<camera::OpenCamera>> opened = error_message("not opened yet");
  // The fake camera answers discovery a moment before it accepts a controller.
  testing::wait_for([&] { return (opened = backend.open(never)).ok(); }, 10s);
  INFO(opened.error_text());
  REQUIRE(opened.ok());
  return std::move(opened).value();
}

int grab_frames(camera::OpenCamera& open, int wanted) {
  Frame frame;
  int frames = 0;
  for (int attempt = 0; attempt < 100 && frames < wanted; ++attempt)
    if (open.grab(200ms, frame).kind == camera::GrabResult::Kind::frame) ++frames;
  return frames;
}

}  // namespace

TEST_CASE("camera: aravis hands over a frame already received at once, even while the camera stops answering",
          "[camera][aravis][threads]") {
  // Under auto exposure the exposure is read from the camera once a second. Done on the grab path,
  // that GVCP read held a received frame back for Aravis' retries (seconds) whenever the camera had
  // just stopped answering; on the backend's monitor thread it holds nothing back.
  if (!fake_camera_usable()) return;
  testing::ChildProcess fake({kFakeCamera, "-i", "127.0.0.1"}, testing::ChildProcess::Output::discard);
  REQUIRE(fake.started());
  REQUIRE(testing::wait_for([] { return gvcp_answers(); }, 10s));

  auto backend = camera::make_aravis_backend(fake_camera_settings());
  auto open = open_camera(*backend);
  REQUIRE(grab_frames(*open, 5) == 5);

  // Frames pile up in the stream's buffers while nobody grabs, for longer than the exposure's
  // refresh period; then the camera freezes (no frames, no GVCP answers).
  std::this_thread::sleep_for(1500ms);
  fake.signal(SIGSTOP);
  Frame frame;
  const auto start = std::chrono::steady_clock::now();
  const auto result = open->grab(1000ms, frame);
  const auto took = std::chrono::steady_clock::now() - start;
  fake.signal(SIGCONT);
  REQUIRE(result.kind == camera::GrabResult::Kind::frame);
  CHECK(took < 200ms);
  CHECK(frame.host_ns < frame.received_ns);

  open.reset();
  backend.reset();
}

TEST_CASE("camera: aravis closes a GigE camera that died at once, and its backend leaves no thread behind",
          "[camera][aravis][threads]") {
  if (!fake_camera_usable()) return;
  auto fake = std::make_unique<testing::ChildProcess>(
      std::vector<std::string>{kFakeCamera, "-i", "127.0.0.1"}, testing::ChildProcess::Output::discard);
  REQUIRE(fake->started());
  REQUIRE(testing::wait_for([] { return gvcp_answers(); }, 10s));

  // GLib starts some threads of its own on first use and keeps them for the process: one camera
  // opened and closed first, so that only what the backend under test starts is counted.
  {
    auto warm_up = camera::make_aravis_backend(fake_camera_settings());
    auto open = open_camera(*warm_up);
    REQUIRE(grab_frames(*open, 2) == 2);
  }
  const auto threads_before = testing::thread_count();

  auto backend = camera::make_aravis_backend(fake_camera_settings());
  auto open = open_camera(*backend);
  REQUIRE(grab_frames(*open, 3) == 3);

  // The camera freezes (a camera unplugged: no answer at all, where a killed process on the
  // loopback would be refused at once); Aravis' heartbeat notices and the grab path says so.
  fake->signal(SIGSTOP);
  Frame frame;
  REQUIRE(testing::wait_for([&] { return open->grab(100ms, frame).kind == camera::GrabResult::Kind::lost; },
                            20s));

  // Closing it does not wait for the GVCP retries of its release: the driver can look again at once.
  auto start = std::chrono::steady_clock::now();
  open.reset();
  CHECK(std::chrono::steady_clock::now() - start < 1s);

  // The backend waits for that release: once it is gone, nothing it or Aravis started still runs.
  start = std::chrono::steady_clock::now();
  backend.reset();
  const auto release_took = std::chrono::steady_clock::now() - start;
  CHECK(testing::thread_count_settles_at(threads_before, 200ms));
  INFO("the release took " << std::chrono::duration_cast<std::chrono::milliseconds>(release_took).count()
                           << " ms");
  INFO("threads before " << threads_before << ", after " << testing::thread_count());
  CHECK(testing::thread_count() == threads_before);
}
