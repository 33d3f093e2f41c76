// Writes a recording of a simulated sensor session without waiting for real time: the transport
// events a live driver would have recorded (handshake, time sync, stream), with the scans of a
// simulated scene or of any other scan source (real scans read from a file, say) as the presented
// sensor (UTM-30LX-EW by default) would send them. Used for the demo, the replay benchmarks, soak
// runs and the evaluation of real scans through the daemon, where minutes of data are needed in
// seconds.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "ugvwatch/frame.hpp"

#include "ugvwatch/replay/result.hpp"
#include "ugvwatch/sim/scenarios.hpp"
#include "ugvwatch/sim/sensor_profile.hpp"
#include "ugvwatch/sim/simulated_sensor.hpp"

namespace ugvwatch::sim {

struct SynthesisOptions {
  ScenarioKind scene = ScenarioKind::gym_moving;
  std::uint64_t seed = 1;
  double seconds = 60.0;  // at most; a source that runs dry ends the recording earlier
  hokuyo::SensorParameters sensor = utm30lx_ew_parameters();
  // The scans; null: the scene (`scene`, `seed`) seen by `sensor`.
  std::shared_ptr<ScanSource> source;
  std::string source_description;  // the manifest's laser source; empty: the scene's name and seed
  std::int64_t start_ns = 1'765'700'000'000'000'000;  // CLOCK_REALTIME of the session start
  std::string node = "ugv1";
  // Camera frames of the same scene, camera_fps per second, each drawn by render_frame for the
  // scene time (ns from the session start) of the middle of its exposure; it fills the frame's size,
  // stride and pixels. Without a render function the recording is laser-only.
  double camera_fps = 30.0;
  std::function<void(std::int64_t scene_ns, Frame& frame)> render_frame;
};

struct SynthesisCounts {
  std::uint64_t scans = 0;
  std::uint64_t frames = 0;
};

replay::Result<SynthesisCounts> synthesize_recording(const std::filesystem::path& dir, const SynthesisOptions& options);

}  // namespace ugvwatch::sim
