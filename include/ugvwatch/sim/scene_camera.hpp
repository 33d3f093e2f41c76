// A camera looking at a simulated scene: semi-synthetic frames (real pedestrians composited onto
// real backgrounds) of the people the laser simulator places, seen from the platform's current
// pitch. The same rendering serves tests, benchmarks, the evaluation and `ugvwatch sim --camera`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "ugvwatch/config/config.hpp"
#include "ugvwatch/frame.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"
#include "ugvwatch/vision/frame_synthesis.hpp"

namespace ugvwatch::sim {

// The pedestrian sprites of OpenCV's sample video (Debian: opencv-doc), built on first use and
// cached in `cache_dir`. Throws std::runtime_error when the video is not installed.
[[nodiscard]] std::shared_ptr<const vision::synthesis::SpriteLibrary> load_sample_sprites(
    const std::filesystem::path& cache_dir);

// The people of a simulated scan as the frame synthesizer places them (laser-frame positions of a
// level platform; the pitch is applied by the renderer). Each person keeps one sprite.
[[nodiscard]] std::vector<vision::synthesis::SyntheticPerson> synthetic_people(const SimulatedScan& truth);

class SceneFrameRenderer {
 public:
  // Frames of the camera that `calibration` describes, `width` x `height`, on the first of the
  // default sample backgrounds. `sprites` is shared with the caller and outlives nothing here.
  SceneFrameRenderer(const config::CalibrationSettings& calibration, int width, int height,
                     std::shared_ptr<const vision::synthesis::SpriteLibrary> sprites);

  // The scene as `truth` describes it; `seed` varies the sensor noise from frame to frame.
  void render(const SimulatedScan& truth, std::uint64_t seed, cv::Mat& out) const;
  // Same, into a pipeline frame (size, stride and pixels; the pixel buffer's capacity is kept).
  void render(const SimulatedScan& truth, std::uint64_t seed, Frame& frame) const;

  [[nodiscard]] const vision::synthesis::FrameSynthesizer& synthesizer() const { return synthesizer_; }

 private:
  std::shared_ptr<const vision::synthesis::SpriteLibrary> sprites_;
  vision::synthesis::FrameSynthesizer synthesizer_;
};

}  // namespace ugvwatch::sim
