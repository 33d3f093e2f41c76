// End to end through a real GigE Vision stack: the simulated UTM-30LX-EW over TCP and a GigE
// camera served on the loopback by Aravis' fake camera, showing the same scene with real
// pedestrians composited in → the daemon's own Aravis backend discovers and streams it, pairs the
// frames with the scans, runs the vision module and fuses → UDP datagrams.
#include <catch2/catch.hpp>
#include <cmath>

#include "camera_scene.hpp"
#include "daemon_rig.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/sim/fake_gige_camera.hpp"
#include "ugvwatch/sim/scene_camera.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

// The camera's view of the scene, with its sprites made before any scene time starts.
std::shared_ptr<const sim::SceneFrameRenderer> scene_renderer(const config::Config& config) {
  std::shared_ptr<const vision::synthesis::SpriteLibrary> sprites;
  try {
    sprites = sim::load_sample_sprites(std::filesystem::path(UGVWATCH_TEST_CACHE) / "sprites");
  } catch (const std::exception& e) {
    FAIL(e.what());
  }
  return std::make_shared<const sim::SceneFrameRenderer>(config.calibration, config.camera.width,
                                                         config.camera.height, sprites);
}

}  // namespace

TEST_CASE("daemon: a GigE Vision camera on the loopback, streamed by the Aravis backend, fused with the laser",
          "[daemon][e2e][camera][aravis]") {
  testing::UdpCollector alarms;
  auto config = testing::daemon_config(
      1, alarms.port(), {"camera.backend=\"aravis\"", "camera.id=\"127.0.0.1\"", "camera.fps=20.0"});
  const auto renderer = scene_renderer(config);
  sim::SimulatedSensor sensor(
      {}, std::make_unique<sim::SceneScanSource>(testing::kCameraScene, testing::kCameraSceneSeed,
                                                 testing::kCameraSceneStartNs));
  const auto epoch_ns = realtime_ns();
  sensor.start();
  config.laser.address.endpoint.port = sensor.port();
  sim::FakeGigECamera camera(
      "127.0.0.1", std::make_unique<sim::SceneSimulator>(testing::kCameraScene, testing::kCameraSceneSeed),
      renderer, epoch_ns, testing::kCameraSceneStartNs);

  testing::DaemonThread daemon({}, config);
  daemon.start();
  const auto messages = alarms.collect(7s);
  CHECK(daemon.stop() == 0);

  std::size_t heartbeats_camera_ok = 0, in_view = 0, in_view_with_camera = 0, with_camera = 0;
  for (const auto& m : messages) {
    if (const auto* hb = std::get_if<output::HeartbeatMessage>(&m)) {
      if (hb->camera == SensorState::ok && hb->frames_hz > 0) ++heartbeats_camera_ok;
      continue;
    }
    for (const auto& h : std::get<output::DetectionMessage>(m).humans) {
      if (h.p_camera) {
        ++with_camera;
        CHECK(h.in_camera);
        CHECK(h.p == Approx((h.p_laser + *h.p_camera) / 2).margin(0.002));  // fusion.rule = "mean"
      }
      const double bearing = std::atan2(h.y, h.x) * 180.0 / M_PI;
      if (std::abs(bearing) < 25.0 && h.range > 4.5 && h.range < 14.0) {
        ++in_view;
        if (h.p_camera) ++in_view_with_camera;
      }
    }
  }
  INFO("frames rendered by the fake camera: " << camera.frames_rendered() << ", skipped: " << camera.frames_skipped());
  // The camera was discovered, streamed and reported ok; its frames were the scene's (every one
  // filled by the renderer, none left as Aravis' test pattern).
  CHECK(heartbeats_camera_ok >= 3);
  CHECK(camera.frames_rendered() >= 40);
  CHECK(camera.frames_skipped() == 0);
  // Humans reported where the camera looks were classified by it. A frame may miss its scan's
  // tolerance now and then on a loaded machine, so most, not all.
  REQUIRE(in_view >= 20);
  CHECK(in_view_with_camera * 10 >= in_view * 8);
  CHECK(with_camera >= in_view_with_camera);
}

TEST_CASE("daemon: a GigE camera that vanishes leaves the daemon laser-only, and is streamed again when it is back",
          "[daemon][fault][camera][aravis]") {
  testing::UdpCollector alarms;
  auto config = testing::daemon_config(1, alarms.port(),
                                       {"camera.backend=\"aravis\"", "camera.id=\"127.0.0.1\"", "camera.fps=20.0",
                                        "alarm.heartbeat_hz=5.0", "alarm.send_empty=true"});
  const auto renderer = scene_renderer(config);
  sim::SimulatedSensor sensor(
      {}, std::make_unique<sim::SceneScanSource>(testing::kCameraScene, testing::kCameraSceneSeed,
                                                 testing::kCameraSceneStartNs));
  const auto epoch_ns = realtime_ns();
  sensor.start();
  config.laser.address.endpoint.port = sensor.port();
  const auto make_camera = [&] {
    return std::make_unique<sim::FakeGigECamera>(
        "127.0.0.1", std::make_unique<sim::SceneSimulator>(testing::kCameraScene, testing::kCameraSceneSeed),
        renderer, epoch_ns, testing::kCameraSceneStartNs);
  };
  auto camera = make_camera();

  testing::DaemonThread daemon({}, config);
  daemon.start();
  const auto before = alarms.collect(4s);
  camera.reset();  // unplugged
  const auto without = alarms.collect(6s);
  camera = make_camera();  // plugged back in
  const auto after = alarms.collect(8s);
  CHECK(daemon.stop() == 0);

  const auto camera_states = [](const std::vector<output::AlarmMessage>& ms) {
    std::vector<SensorState> states;
    for (const auto& m : ms) {
      if (const auto* hb = std::get_if<output::HeartbeatMessage>(&m)) states.push_back(hb->camera);
    }
    return states;
  };
  const auto cycles = [](const std::vector<output::AlarmMessage>& ms) {
    return std::count_if(ms.begin(), ms.end(), [](const auto& m) { return std::holds_alternative<output::DetectionMessage>(m); });
  };
  const auto sb = camera_states(before), sw = camera_states(without), sa = camera_states(after);
  REQUIRE_FALSE(sb.empty());
  REQUIRE_FALSE(sw.empty());
  REQUIRE_FALSE(sa.empty());
  CHECK(sb.back() == SensorState::ok);
  // Gone: the heartbeat says so (stale, then down), and the laser goes on at full rate.
  CHECK(std::any_of(sw.begin(), sw.end(), [](SensorState s) { return s == SensorState::down; }));
  CHECK(sw.back() != SensorState::ok);
  CHECK(cycles(without) >= 200);
  // Back: found and streamed again without any intervention.
  CHECK(sa.back() == SensorState::ok);
  CHECK(cycles(after) >= 250);
}
