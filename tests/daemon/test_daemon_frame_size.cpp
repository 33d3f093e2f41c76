// ugvwatchd as a process on a recording whose frames are not of the size the configuration's
// calibration is for (a recording replayed under another setup). The frame size rule
// (docs/cameras.md): an integer binning is used with scaled intrinsics, any other size is refused,
// the camera "down" with the reason in the heartbeat, the laser alone alarming. Before, the vision
// stage threw on a worker thread and the process aborted (exit 134).
#include <unistd.h>

#include <catch2/catch.hpp>

#include "daemon_rig.hpp"
#include "support/child_process.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/sim/recording_synthesizer.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kScans = 120;  // 3 s at 40 Hz

// A 3 s recording, laser and 30 fps camera frames of 752 x 480 (textured, no people drawn).
struct Recording {
  testing::TempDir tmp;
  fs::path dir = tmp / "recording";
  Recording() {
    sim::SynthesisOptions synthesis;
    // Several walkers, some of them in front of the camera.
    synthesis.scene = sim::ScenarioKind::gym_moving;
    synthesis.seconds = 3;
    synthesis.camera_fps = 30;
    synthesis.render_frame = testing::textured_frame;
    const auto made = sim::synthesize_recording(dir, synthesis);
    if (!made) throw std::runtime_error(made.error().message);
  }
};

struct Replayed {
  int exit_code = -1;
  std::string log;
  std::vector<output::DetectionMessage> detections;
  std::vector<output::HeartbeatMessage> heartbeats;
};

// ugvwatchd --replay at full speed with these settings, until it ends by itself.
Replayed replay_with(const Recording& recording, const std::vector<std::string>& sets) {
  testing::UdpCollector alarms;
  std::vector<std::string> argv = {UGVWATCH_DAEMON_PATH, "--replay", recording.dir.string(), "--replay-speed", "0"};
  std::vector<std::string> all = {"camera.backend=\"aravis\"",
                                  "alarm.destinations=[\"127.0.0.1:" + std::to_string(alarms.port()) + "\"]",
                                  "alarm.send_empty=true", "laser_model.path=\"" + testing::simulator_laser_model() + "\"",
                                  std::string("laser_model.threshold=") + testing::kSimulatorModelThreshold,
                                  // Fused by "max", every human the laser reports stays reported and
                                  // carries its P_camera when the camera saw it.
                                  "fusion.rule=\"max\""};
  all.insert(all.end(), sets.begin(), sets.end());
  for (const auto& s : all) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  testing::ChildProcess daemon(argv);
  Replayed out;
  const auto deadline = std::chrono::steady_clock::now() + 90s;
  while (out.detections.size() < kScans && std::chrono::steady_clock::now() < deadline) {
    for (auto& m : alarms.collect(200ms)) {
      if (auto* d = std::get_if<output::DetectionMessage>(&m)) out.detections.push_back(std::move(*d));
      else out.heartbeats.push_back(std::get<output::HeartbeatMessage>(m));
    }
  }
  out.exit_code = daemon.finish(30s);
  out.log = daemon.err();
  return out;
}

std::size_t humans_with_camera(const Replayed& r) {
  std::size_t n = 0;
  for (const auto& d : r.detections)
    for (const auto& h : d.humans) n += h.p_camera.has_value() ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("ugvwatchd: a recording of another frame size than the calibration's is replayed laser-only with the camera down and why",
          "[daemon][process][replay][camera]") {
  const Recording recording;
  const auto r = replay_with(recording, {"camera.width=640", "camera.height=480"});
  INFO(r.log);
  CHECK(r.exit_code == 0);
  // Every scan was processed and reported, by the laser alone.
  CHECK(r.detections.size() == kScans);
  CHECK(humans_with_camera(r) == 0);
  REQUIRE_FALSE(r.heartbeats.empty());
  for (const auto& hb : r.heartbeats) {
    CHECK(hb.laser == SensorState::ok);
    CHECK(hb.camera == SensorState::down);
    CHECK(hb.camera_reason ==
          "frame 752x480, calibration is for 640x480 (neither that size nor an integer binning of it)");
  }
  CHECK_THAT(r.log, Catch::Contains("camera refused: frame 752x480, calibration is for 640x480"));
}

TEST_CASE("ugvwatchd: a recording at half the calibration's size is classified with the intrinsics halved",
          "[daemon][process][replay][camera]") {
  const Recording recording;
  // The reference: the calibration made for the recording's own 752 x 480.
  const auto native = replay_with(recording, {});
  // The same camera calibrated at 1504 x 960 (twice the focal length and principal point, as a
  // full-resolution calibration of a 2x-binned camera would be); its frames are 2x binned.
  const auto binned = replay_with(recording, {"camera.width=1504", "camera.height=960", "calibration.fx=1329.2",
                                         "calibration.fy=1329.2", "calibration.cx=752.5", "calibration.cy=480.5"});
  INFO(binned.log);
  CHECK(native.exit_code == 0);
  CHECK(binned.exit_code == 0);
  CHECK(binned.detections.size() == kScans);
  REQUIRE_FALSE(binned.heartbeats.empty());
  for (const auto& hb : binned.heartbeats) {
    CHECK(hb.camera == SensorState::ok);
    CHECK_FALSE(hb.camera_reason.has_value());
  }
  CHECK_THAT(binned.log, Catch::Contains("intrinsics scaled"));
  // Scaled back, the calibration is the reference's to the pixel (cx' = (752.5 + 0.5) / 2 - 0.5 =
  // 376): the camera sees the same humans with the same probabilities.
  REQUIRE(native.detections.size() == binned.detections.size());
  CHECK(humans_with_camera(native) > 20);
  CHECK(humans_with_camera(binned) == humans_with_camera(native));
  for (std::size_t i = 0; i < native.detections.size(); ++i) {
    const auto& a = native.detections[i];
    const auto& b = binned.detections[i];
    REQUIRE(a.humans.size() == b.humans.size());
    for (std::size_t k = 0; k < a.humans.size(); ++k) {
      REQUIRE(a.humans[k].p_camera.has_value() == b.humans[k].p_camera.has_value());
      if (a.humans[k].p_camera) CHECK(*b.humans[k].p_camera == Approx(*a.humans[k].p_camera).margin(0.002));
    }
  }
}
