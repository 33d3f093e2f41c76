#include <stdexcept>

#include "ugvwatch/sim/scene_camera.hpp"

namespace ugvwatch::sim {

namespace syn = vision::synthesis;

std::shared_ptr<const syn::SpriteLibrary> load_sample_sprites(const std::filesystem::path& cache_dir) {
  const auto video = syn::find_opencv_sample("vtest.avi");
  if (!video) {
    throw std::runtime_error(
        "vtest.avi of OpenCV's sample data is not installed (Debian package opencv-doc; or set "
        "UGVWATCH_OPENCV_SAMPLES)");
  }
  return std::make_shared<const syn::SpriteLibrary>(syn::SpriteLibrary::load_or_build(*video, cache_dir));
}

std::vector<syn::SyntheticPerson> synthetic_people(const SimulatedScan& truth) {
  std::vector<syn::SyntheticPerson> people;
  people.reserve(truth.people.size());
  for (const auto& p : truth.people) {
    syn::SyntheticPerson person;
    person.x_m = p.position_laser.x;
    person.y_m = p.position_laser.y;
    person.height_m = p.height_m;
    person.sprite = static_cast<std::size_t>(p.id);
    people.push_back(person);
  }
  return people;
}

SceneFrameRenderer::SceneFrameRenderer(const config::CalibrationSettings& calibration, int width, int height,
                                       std::shared_ptr<const syn::SpriteLibrary> sprites)
    : sprites_(std::move(sprites)),
      synthesizer_(vision::CameraModel(calibration, cv::Size(width, height)),
                   sprites_ ? *sprites_ : throw std::invalid_argument("SceneFrameRenderer: no sprites"),
                   syn::load_backgrounds(cv::Size(width, height), syn::default_background_names())) {}

void SceneFrameRenderer::render(const SimulatedScan& truth, std::uint64_t seed, cv::Mat& out) const {
  syn::FrameConditions conditions;
  conditions.pitch_rad = truth.robot.attitude.pitch_rad;
  conditions.seed = seed;
  synthesizer_.render(synthetic_people(truth), 0, conditions, out);
}

void SceneFrameRenderer::render(const SimulatedScan& truth, std::uint64_t seed, Frame& frame) const {
  cv::Mat image;
  render(truth, seed, image);
  frame.width = image.cols;
  frame.height = image.rows;
  frame.stride = image.cols;
  frame.pixels.assign(image.data, image.data + image.total());
}

}  // namespace ugvwatch::sim
