// The vision module on one 752 x 480 semi-synthetic frame: the adaptive-ROI classification of the
// clusters of a typical scan (three or five projected clusters between 4.5 and 14 m, three of them
// people)
// against OpenCV's full-frame detectMultiScale with the same default people detector and its
// default parameters. Goal: the ROI path for five clusters costs at most 1/30 of the full frame
// (`ugvwatch bench` prints the ratios). Both run on one thread (cv::setNumThreads(1)): the
// pipeline gives each worker its own clusters.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>
#include <optional>
#include <vector>

#include "ugvwatch/vision/frame_synthesis.hpp"
#include "ugvwatch/vision/vision_detector.hpp"

namespace {

using namespace ugvwatch;
using namespace ugvwatch::vision;

struct Scene {
  cv::Mat frame;
  std::vector<laser::Cluster> clusters;
};

std::optional<Scene> make_scene() {
  const auto video = synthesis::find_opencv_sample("vtest.avi");
  if (!video) return std::nullopt;
  const auto library = synthesis::SpriteLibrary::load_or_build(
      *video, std::filesystem::temp_directory_path() / "ugvwatch-vision-sprites");
  auto backgrounds = synthesis::load_backgrounds({752, 480}, synthesis::default_background_names());
  if (backgrounds.empty()) return std::nullopt;
  const CameraModel camera(vision::CameraGeometry{}, {752, 480});
  const synthesis::FrameSynthesizer synth(camera, library, std::move(backgrounds));
  const std::vector<synthesis::SyntheticPerson> people{
      {4.5, 1.0, 1.75, 3}, {8.0, -1.5, 1.70, 20}, {11.0, 2.0, 1.80, 41}};
  Scene scene;
  synth.render(people, 0, synthesis::FrameConditions{}, scene.frame);
  for (const auto& p : people) scene.clusters.push_back(synthesis::person_cluster(p, 0.0));
  // Two objects that are not people: a pole and a bin.
  scene.clusters.push_back(synthesis::person_cluster({6.0, -3.0, 1.75, 0}, 0.0));
  scene.clusters.push_back(synthesis::person_cluster({14.0, -4.0, 1.75, 0}, 0.0));
  return scene;
}

const std::optional<Scene>& scene() {
  static const std::optional<Scene> s = make_scene();
  return s;
}

void BM_VisionAdaptiveRois(benchmark::State& state) {
  if (!scene()) {
    state.SkipWithError("OpenCV sample data (opencv-doc) not installed");
    return;
  }
  cv::setNumThreads(1);
  const VisionDetector detector(CameraModel(vision::CameraGeometry{}, {752, 480}),
                                default_people_model(), VisionOptions{});
  RoiWorkspace ws;
  std::vector<ClusterVision> out;
  const std::span<const laser::Cluster> clusters(scene()->clusters.data(), std::size_t(state.range(0)));
  int windows = 0;
  for (auto _ : state) {
    detector.classify_all(scene()->frame, clusters, out, ws);
    windows = 0;
    for (const auto& c : out) windows += c.decision.windows;
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["clusters"] = double(clusters.size());
  state.counters["windows"] = windows;
}
BENCHMARK(BM_VisionAdaptiveRois)->Arg(3)->Arg(5)->Unit(benchmark::kMillisecond);

void BM_VisionFullFrameDetectMultiScale(benchmark::State& state) {
  if (!scene()) {
    state.SkipWithError("OpenCV sample data (opencv-doc) not installed");
    return;
  }
  cv::setNumThreads(1);
  cv::HOGDescriptor hog;
  hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  std::vector<cv::Rect> found;
  for (auto _ : state) {
    hog.detectMultiScale(scene()->frame, found);
    benchmark::DoNotOptimize(found.data());
  }
  state.counters["found"] = double(found.size());
}
BENCHMARK(BM_VisionFullFrameDetectMultiScale)->Unit(benchmark::kMillisecond);

}  // namespace
