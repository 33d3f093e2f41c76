// The benchmarks' live camera: the gym_moving scene seen by a simulated camera, its frames
// rendered before a run starts, and a camera that delivers them at its frame rate.
#pragma once

#include <algorithm>
#include <filesystem>
#include <memory>
#include <vector>

#include "ugvwatch/camera/simulated_camera.hpp"
#include "ugvwatch/config/config.hpp"
#include "ugvwatch/sim/scene_camera.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"

namespace ugvwatch::bench {

// The same scene seen by a simulated camera: real pedestrians composited where its people stand.
// The sprites are cut out of OpenCV's sample video once (seconds), before any timing starts.
inline std::shared_ptr<const vision::synthesis::SpriteLibrary> sprites() {
  static const auto library =
      sim::load_sample_sprites(std::filesystem::temp_directory_path() / "ugvwatch-bench-sprites");
  return library;
}

// The frames of the run are rendered before it starts, as a camera's DMA would deliver them: the
// compositing of semi-synthetic frames is the simulator's cost, not the daemon's, and must not
// compete with the pipeline for the two cores.
inline std::shared_ptr<const std::vector<Frame>> prerender_frames(const config::Config& config, double fps,
                                                                  double seconds) {
  const sim::SceneFrameRenderer renderer(config.calibration, config.camera.width, config.camera.height,
                                         sprites());
  sim::SceneSimulator scene(sim::ScenarioKind::gym_moving, 3);
  const auto period_ns = static_cast<std::int64_t>(1e9 / fps);
  auto frames = std::make_shared<std::vector<Frame>>();
  for (std::int64_t t = 0; t < static_cast<std::int64_t>(seconds * 1e9); t += period_ns) {
    frames->emplace_back();
    renderer.render(scene.scan_at(t), frames->size(), frames->back());
  }
  return frames;
}

// Frame k shows the scene at k frame periods after `scene_epoch_ns` (CLOCK_REALTIME).
inline std::unique_ptr<camera::Camera> replaying_camera(std::shared_ptr<const std::vector<Frame>> frames,
                                                        double fps, std::int64_t scene_epoch_ns,
                                                        camera::CameraCallbacks callbacks) {
  const auto period_ns = static_cast<std::int64_t>(1e9 / fps);
  return std::make_unique<camera::SimulatedCamera>(
      fps,
      [frames = std::move(frames), period_ns, scene_epoch_ns](std::int64_t exposure_ns, Frame& frame) {
        const auto k =
            static_cast<std::size_t>(std::max<std::int64_t>(0, exposure_ns - scene_epoch_ns) / period_ns);
        const Frame& source = (*frames)[std::min(k, frames->size() - 1)];
        frame.width = source.width;
        frame.height = source.height;
        frame.stride = source.stride;
        frame.pixels.assign(source.pixels.begin(), source.pixels.end());
      },
      std::move(callbacks));
}

}  // namespace ugvwatch::bench
