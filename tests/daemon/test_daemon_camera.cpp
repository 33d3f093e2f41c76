// End to end with the camera on: the simulated UTM-30LX-EW over TCP and a simulated camera whose
// frames composite real pedestrians where the scene's people stand → the daemon pairs scans and
// frames, runs the vision module on the clusters the camera sees and fuses → UDP datagrams.
#include <catch2/catch.hpp>
#include <cmath>
#include <mutex>

#include "camera_scene.hpp"
#include "daemon_rig.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/camera/simulated_camera.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/sim/recording_synthesizer.hpp"
#include "ugvwatch/sim/scene_camera.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

constexpr double kFps = 30.0;

std::shared_ptr<const vision::synthesis::SpriteLibrary> sprites() {
  static const auto library = [] {
    try {
      return sim::load_sample_sprites(std::filesystem::path(UGVWATCH_TEST_CACHE) / "sprites");
    } catch (const std::exception& e) {
      FAIL(e.what());
      throw;
    }
  }();
  return library;
}

}  // namespace

TEST_CASE("daemon: laser and simulated camera, paired, classified and fused into the datagrams", "[daemon][e2e][camera]") {
  testing::UdpCollector alarms;
  auto config = testing::daemon_config(1, alarms.port(), {"camera.backend=\"aravis\"", "camera.fps=30.0"});
  // The camera renders the scene as it is at the middle of each exposure. Its sprites are made
  // first (minutes in a sanitizer build), so that the scene's timeline starts only when all is ready.
  const auto renderer = std::make_shared<sim::SceneFrameRenderer>(config.calibration, config.camera.width,
                                                                  config.camera.height, sprites());
  const auto boot_ns = realtime_ns();
  sim::SimulatedSensor sensor(
      {}, std::make_unique<sim::SceneScanSource>(testing::kCameraScene, testing::kCameraSceneSeed,
                                                 testing::kCameraSceneStartNs));
  sensor.start();
  config.laser.address.endpoint.port = sensor.port();

  auto scene = std::make_shared<sim::SceneSimulator>(testing::kCameraScene, testing::kCameraSceneSeed);
  daemon::DaemonOptions options;
  options.camera_factory = [&](camera::CameraCallbacks callbacks) -> std::unique_ptr<camera::Camera> {
    return std::make_unique<camera::SimulatedCamera>(
        kFps,
        [renderer, scene, boot_ns](std::int64_t exposure_ns, Frame& frame) {
          const auto truth =
              scene->scan_at(testing::kCameraSceneStartNs + std::max<std::int64_t>(0, exposure_ns - boot_ns));
          renderer->render(truth, frame.seq, frame);
        },
        std::move(callbacks));
  };
  // What a viewer is shown of the camera's regions (docs/view.md): the strongest positive windows,
  // inside their region.
  struct Regions {
    std::size_t classified = 0;
    std::size_t windows_shown = 0;
    std::size_t shown_not_as_counted = 0;  // shown_count is not min(positive_windows, 8)
    std::size_t outside = 0;               // a shown window not within its region
  } regions;
  std::mutex regions_mutex;
  options.cycle_observer = [&](const daemon::ObservedCycle& observed) {
    std::lock_guard lock(regions_mutex);
    for (const auto& r : observed.cycle.regions) {
      if (!r.classified) continue;
      ++regions.classified;
      if (r.shown_count !=
          std::min<std::size_t>(static_cast<std::size_t>(r.positive_windows), r.kShownWindows))
        ++regions.shown_not_as_counted;
      for (std::size_t k = 0; k < r.shown_count; ++k) {
        const auto& b = r.shown_windows[k];
        ++regions.windows_shown;
        if (b.x < r.x - 1 || b.y < r.y - 1 || b.x + b.width > r.x + r.width + 1 ||
            b.y + b.height > r.y + r.height + 1)
          ++regions.outside;
      }
    }
  };
  testing::DaemonThread daemon(options, config);
  daemon.start();
  const auto messages = alarms.collect(6s);
  CHECK(daemon.stop() == 0);
  CHECK(regions.classified > 20);
  CHECK(regions.windows_shown > 0);
  CHECK(regions.shown_not_as_counted == 0);
  CHECK(regions.outside == 0);

  std::size_t heartbeats_ok = 0, in_view = 0, in_view_with_camera = 0, camera_positive = 0, humans_with_camera = 0;
  for (const auto& m : messages) {
    if (const auto* hb = std::get_if<output::HeartbeatMessage>(&m)) {
      if (hb->camera == SensorState::ok && hb->frames_hz > 0) {
        ++heartbeats_ok;
        // At most what the camera renders; less when a slow (sanitizer) build cannot keep up.
        CHECK(hb->frames_hz <= kFps + 5.0);
        CHECK(hb->frames_hz > 5.0);
      }
      continue;
    }
    const auto& d = std::get<output::DetectionMessage>(m);
    for (const auto& h : d.humans) {
      if (!h.p_camera) continue;
      ++humans_with_camera;
      CHECK(h.in_camera);
      CHECK(h.p == Approx((h.p_laser + *h.p_camera) / 2).margin(0.002));  // fusion.rule = "mean"
      if (*h.p_camera >= 0.5) ++camera_positive;
    }
    // Humans the laser reports where the camera looks (inside its 59° and the vision range) must
    // have been seen by the camera.
    for (const auto& h : d.humans) {
      const double bearing = std::atan2(h.y, h.x) * 180.0 / M_PI;
      if (std::abs(bearing) < 25.0 && h.range > 4.5 && h.range < 14.0) {
        ++in_view;
        if (h.p_camera) ++in_view_with_camera;
      }
    }
  }
  INFO(heartbeats_ok << " heartbeats with the camera ok; " << in_view << " humans in view, "
                     << in_view_with_camera << " with P_camera; " << humans_with_camera << " humans with P_camera, "
                     << camera_positive << " of them positive");
  CHECK(heartbeats_ok >= 3);
  // Enough samples for the share below to mean something: the walker is in view for the 6 s the
  // test runs, which an optimised build turns into ~180 reports and a TSan build into ~30.
  REQUIRE(in_view >= 20);
  CHECK(static_cast<double>(in_view_with_camera) / static_cast<double>(in_view) > 0.9);
  CHECK(camera_positive > 0);
}

TEST_CASE("daemon: a camera that is not there leaves the daemon laser-only with camera down", "[daemon][e2e][camera]") {
  testing::UdpCollector alarms;
  sim::SimulatedSensor sensor(
      {}, std::make_unique<sim::SceneScanSource>(testing::kCameraScene, testing::kCameraSceneSeed,
                                                 testing::kCameraSceneStartNs));
  sensor.start();
  // A GigE Vision camera at a loopback address where nothing answers.
  testing::DaemonThread daemon({}, testing::daemon_config(sensor.port(), alarms.port(),
                                                          {"camera.backend=\"aravis\"", "camera.id=\"127.0.0.3\""}));
  daemon.start();
  const auto messages = alarms.collect(3s);
  CHECK(daemon.stop() == 0);
  std::size_t heartbeats = 0, detections = 0;
  for (const auto& m : messages) {
    if (const auto* hb = std::get_if<output::HeartbeatMessage>(&m)) {
      ++heartbeats;
      CHECK(hb->camera == SensorState::down);
      CHECK(hb->frames_hz == 0.0);
    } else {
      const auto& d = std::get<output::DetectionMessage>(m);
      ++detections;
      for (const auto& h : d.humans) CHECK_FALSE(h.p_camera.has_value());
    }
  }
  CHECK(heartbeats >= 2);
  CHECK(detections > 40);  // the laser goes on alone
}

TEST_CASE("daemon: camera.backend = \"replay\" plays a recording's frames beside a live laser, paired and fused",
          "[daemon][e2e][camera][recording]") {
  // The frames of a recorded run of the scene, from where the walker crosses in front of the robot;
  // the live (simulated) laser serves the same scene from the same moment.
  const testing::TempDir tmp;
  const auto dir = tmp / "recording";
  const auto defaults = testing::daemon_config(1, 1);
  const auto renderer = std::make_shared<sim::SceneFrameRenderer>(defaults.calibration, defaults.camera.width,
                                                                  defaults.camera.height, sprites());
  auto scene = std::make_shared<sim::SceneSimulator>(testing::kCameraScene, testing::kCameraSceneSeed);
  sim::SynthesisOptions recorded;
  recorded.scene = testing::kCameraScene;
  recorded.seed = testing::kCameraSceneSeed;
  recorded.seconds = 5.0;
  recorded.camera_fps = kFps;
  recorded.render_frame = [&](std::int64_t scene_ns, Frame& frame) {
    renderer->render(scene->scan_at(testing::kCameraSceneStartNs + scene_ns),
                     static_cast<std::uint64_t>(scene_ns), frame);
  };
  const auto counts = sim::synthesize_recording(dir, recorded);
  REQUIRE(counts);
  REQUIRE(counts.value().frames > 100);

  testing::UdpCollector alarms;
  sim::SimulatedSensor sensor(
      {}, std::make_unique<sim::SceneScanSource>(testing::kCameraScene, testing::kCameraSceneSeed,
                                                 testing::kCameraSceneStartNs));
  sensor.start();
  testing::DaemonThread daemon({}, testing::daemon_config(sensor.port(), alarms.port(),
                                                          {"camera.backend=\"replay\"", "camera.fps=30.0",
                                                           "replay.directory=\"" + dir.string() + "\""}));
  daemon.start();
  const auto messages = alarms.collect(4s);
  CHECK(daemon.stop() == 0);

  std::size_t heartbeats_ok = 0, humans_with_camera = 0, camera_positive = 0;
  for (const auto& m : messages) {
    if (const auto* hb = std::get_if<output::HeartbeatMessage>(&m)) {
      if (hb->camera == SensorState::ok && hb->frames_hz > 0) {
        ++heartbeats_ok;
        // Paced at the recorded rate, not read as fast as the disk goes.
        CHECK(hb->frames_hz <= kFps + 5.0);
        CHECK(hb->frames_hz > 5.0);
      }
      continue;
    }
    for (const auto& h : std::get<output::DetectionMessage>(m).humans) {
      if (!h.p_camera) continue;
      ++humans_with_camera;
      CHECK(h.p == Approx((h.p_laser + *h.p_camera) / 2).margin(0.002));
      if (*h.p_camera >= 0.5) ++camera_positive;
    }
  }
  INFO(heartbeats_ok << " heartbeats with the camera ok; " << humans_with_camera << " humans with P_camera, "
                     << camera_positive << " of them positive");
  CHECK(heartbeats_ok >= 2);
  CHECK(humans_with_camera >= 10);
  CHECK(camera_positive > 0);
}
