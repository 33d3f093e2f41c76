// ugvwatchd as a process with Aravis' fake GigE camera (arv-fake-gv-camera-0.8, at most
// 2048 x 2048) configured for a size it cannot give. The Aravis backend clamps the region and
// streams 2048 x 2048; the frame size rule (docs/cameras.md) decides what the daemon does with it.
// Before, the vision stage threw std::invalid_argument on a worker thread and the daemon aborted
// ("terminate called recursively", exit 134): under systemd a restart loop without laser alarms.
#include <signal.h>

#include <catch2/catch.hpp>
#include <cstdlib>

#include "aravis/gvcp_probe.hpp"
#include "camera_scene.hpp"
#include "daemon_rig.hpp"
#include "support/child_process.hpp"
#include "support/wait_for.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

constexpr const char* kFakeCamera = "arv-fake-gv-camera-0.8";

bool fake_camera_installed() {
  return std::system((std::string("command -v ") + kFakeCamera + " > /dev/null 2>&1").c_str()) == 0;
}

bool gvcp_answers() {
  std::atomic<bool> never{false};
  return camera::probe_gvcp("127.0.0.1", 300ms, never).ok();
}

struct Run {
  int exit_code = -1;
  std::string log;
  std::vector<output::DetectionMessage> detections, last_detections;  // the whole run; its last 2 s
  std::vector<output::HeartbeatMessage> heartbeats, last_heartbeats;
};

void sort_into(std::vector<output::AlarmMessage> messages, std::vector<output::DetectionMessage>& detections,
               std::vector<output::HeartbeatMessage>& heartbeats) {
  for (auto& m : messages) {
    if (auto* d = std::get_if<output::DetectionMessage>(&m)) detections.push_back(std::move(*d));
    else heartbeats.push_back(std::get<output::HeartbeatMessage>(m));
  }
}

// The fake camera on 127.0.0.1, the simulated laser, and ugvwatchd with `sets` for 12 s, then SIGTERM.
Run run_daemon(const std::vector<std::string>& sets) {
  testing::ChildProcess fake({kFakeCamera, "-i", "127.0.0.1"}, testing::ChildProcess::Output::discard);
  REQUIRE(fake.started());
  REQUIRE(testing::wait_for([] { return gvcp_answers(); }, 10s));
  sim::SimulatedSensor sensor(
      {}, std::make_unique<sim::SceneScanSource>(testing::kCameraScene, testing::kCameraSceneSeed,
                                                 testing::kCameraSceneStartNs));
  sensor.start();
  testing::UdpCollector alarms;
  std::vector<std::string> argv = {UGVWATCH_DAEMON_PATH};
  std::vector<std::string> all = {"laser.address=\"tcp://127.0.0.1:" + std::to_string(sensor.port()) + "\"",
                                  "camera.backend=\"aravis\"", "camera.id=\"127.0.0.1\"", "camera.fps=20.0",
                                  "alarm.destinations=[\"127.0.0.1:" + std::to_string(alarms.port()) + "\"]",
                                  "alarm.send_empty=true", "alarm.heartbeat_hz=2.0",
                                  "laser_model.path=\"" + testing::simulator_laser_model() + "\"",
                                  std::string("laser_model.threshold=") + testing::kSimulatorModelThreshold};
  all.insert(all.end(), sets.begin(), sets.end());
  for (const auto& s : all) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  testing::ChildProcess daemon(argv);
  REQUIRE(daemon.started());
  Run out;
  sort_into(alarms.collect(10s), out.detections, out.heartbeats);
  sort_into(alarms.collect(2s), out.last_detections, out.last_heartbeats);
  out.detections.insert(out.detections.end(), out.last_detections.begin(), out.last_detections.end());
  out.heartbeats.insert(out.heartbeats.end(), out.last_heartbeats.begin(), out.last_heartbeats.end());
  // Still running after 12 s: it takes the signal and stops cleanly (an aborted process cannot).
  ::kill(daemon.pid(), SIGTERM);
  out.exit_code = daemon.finish(10s);
  out.log = daemon.err();
  return out;
}

std::size_t humans_with_camera(const std::vector<output::DetectionMessage>& detections) {
  std::size_t n = 0;
  for (const auto& d : detections)
    for (const auto& h : d.humans) n += h.p_camera.has_value() ? 1 : 0;
  return n;
}

bool can_run() {
  if (!fake_camera_installed()) {
    WARN("skipped: " << kFakeCamera << " is not installed (Debian package aravis-tools)");
    return false;
  }
  if (gvcp_answers()) {
    WARN("skipped: a GigE Vision device already answers on 127.0.0.1:3956; this test needs the address to itself");
    return false;
  }
  return true;
}

}  // namespace

TEST_CASE("ugvwatchd: a GigE camera whose frames do not fit the calibration is refused and the laser alarms on",
          "[daemon][process][camera][aravis]") {
  if (!can_run()) return;
  const auto r = run_daemon({"camera.width=4000", "camera.height=3000"});
  INFO(r.log);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.log, Catch::Contains("4000x3000 is outside the camera's"));  // the driver clamped
  CHECK_THAT(r.log, Catch::Contains("camera refused: frame 2048x2048, calibration is for 4000x3000"));
  // The laser goes on at its rate to the end; the camera contributes nothing.
  CHECK(r.detections.size() > 200);
  CHECK(r.last_detections.size() > 40);
  CHECK(humans_with_camera(r.detections) == 0);
  // Never "ok": down, first while it opens, then because its frames are refused, and it says so.
  REQUIRE(r.last_heartbeats.size() >= 2);
  for (const auto& hb : r.heartbeats) CHECK(hb.camera != SensorState::ok);
  for (const auto& hb : r.last_heartbeats) {
    CHECK(hb.laser == SensorState::ok);
    CHECK(hb.camera == SensorState::down);
    CHECK(hb.camera_reason ==
          "frame 2048x2048, calibration is for 4000x3000 (neither that size nor an integer binning of it)");
  }
}

TEST_CASE("ugvwatchd: a GigE camera giving half the calibration's size is used with the intrinsics halved",
          "[daemon][process][camera][aravis]") {
  if (!can_run()) return;
  // Calibrated at 4096 x 4096 (an 80 degree lens); the fake camera gives 2048 x 2048: 2x binning.
  // Fused by "max", a human the laser reports stays reported whatever the camera says of Aravis'
  // test pattern, and carries its P_camera.
  const auto r = run_daemon({"camera.width=4096", "camera.height=4096", "calibration.fx=2400.0",
                             "calibration.fy=2400.0", "calibration.cx=2047.5", "calibration.cy=2047.5",
                             "fusion.rule=\"max\""});
  INFO(r.log);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.log, Catch::Contains("intrinsics scaled"));
  CHECK_FALSE(r.log.find("camera refused") != std::string::npos);
  CHECK(r.last_detections.size() > 20);
  REQUIRE(r.last_heartbeats.size() >= 2);
  for (const auto& hb : r.last_heartbeats) {
    CHECK(hb.camera == SensorState::ok);
    CHECK_FALSE(hb.camera_reason.has_value());
    CHECK(hb.frames_hz > 0.0);
  }
  // The clusters in its view were classified on its frames.
  CHECK(humans_with_camera(r.detections) > 10);
}
