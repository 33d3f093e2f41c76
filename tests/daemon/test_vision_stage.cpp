// The daemon's vision stage and OpenCV's process-wide state: the stage's helper threads are its
// own, and building, running or destroying it leaves OpenCV's thread count as its owner set it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <opencv2/core/utility.hpp>
#include <optional>

#include "ugvwatch/laser/cluster.hpp"
#include "ugvwatch/vision/svm_model.hpp"
#include "vision_stage.hpp"

using namespace ugvwatch;

namespace {

// Whether OpenCV's parallel_for_ splits its work. Off (setNumThreads(0)), the body runs once over
// the whole range; on, once per stripe. getNumThreads() cannot tell: with Debian's TBB backend it
// still reports the last positive count after setNumThreads(0).
bool opencv_splits_work() {
  std::atomic<int> calls{0};
  cv::parallel_for_(cv::Range(0, 8), [&](const cv::Range&) { ++calls; }, 8);
  return calls > 1;
}

}  // namespace

TEST_CASE("vision stage: its helper threads leave OpenCV's process-wide thread count as it was",
          "[daemon][vision][threads]") {
  const int original = cv::getNumThreads();
  cv::setNumThreads(3);  // a count of someone else's choosing, neither OpenCV's default nor "off"
  REQUIRE(cv::getNumThreads() == 3);
  REQUIRE(opencv_splits_work());
  {
    const config::CalibrationSettings calibration;
    const cv::Size size(752, 480);
    auto detector = std::make_unique<vision::VisionDetector>(vision::CameraModel(calibration, size),
                                                             vision::default_people_model(),
                                                             vision::VisionOptions::from_settings({}));
    daemon::VisionStage stage(std::move(detector), calibration, 2);
    CHECK(opencv_splits_work());

    // Three people-sized clusters ahead, so that the job is spread over the helpers.
    Frame frame;
    frame.width = size.width;
    frame.height = size.height;
    frame.stride = size.width;
    frame.pixels.assign(static_cast<std::size_t>(size.area()), 128);
    std::vector<laser::LaserDetection> detections;
    for (const double x : {4.0, 5.0, 6.0})
      detections.push_back({laser::make_cluster({0, 1, 2}, {{x, -0.15}, {x - 0.05, 0.0}, {x, 0.15}}), 1.0, 0.9});
    std::vector<std::optional<double>> p_camera(detections.size());
    stage.classify(frame, detections, p_camera);
    CHECK(std::all_of(p_camera.begin(), p_camera.end(), [](const auto& p) { return p.has_value(); }));
    CHECK(opencv_splits_work());
  }
  CHECK(opencv_splits_work());
  CHECK(cv::getNumThreads() == 3);
  cv::setNumThreads(original);
}
