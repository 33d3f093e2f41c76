// The daemon's vision stage and OpenCV's process-wide state: the stage's helper threads are its
// own, and building, running or destroying it leaves OpenCV's thread count as its owner set it.
// Also its reuse of a frame's regions, and the laser's half of a cycle run beside it.
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "ugvwatch/laser/cluster.hpp"
#include "ugvwatch/vision/svm_model.hpp"
#include "ugvwatch/vision/vision_detector.hpp"
#include "ugvwatch/wiring/vision_options.hpp"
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

// A frame of blurred noise: texture for HOG, the same for the same seed.
Frame textured_frame(cv::Size size, std::uint64_t seq, int seed) {
  Frame frame;
  frame.seq = seq;
  frame.width = size.width;
  frame.height = size.height;
  frame.stride = size.width;
  frame.pixels.resize(static_cast<std::size_t>(size.area()));
  cv::Mat pixels(size, CV_8UC1, frame.pixels.data());
  cv::RNG rng(seed);
  rng.fill(pixels, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(pixels, pixels, {0, 0}, 1.5);
  return frame;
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
                                                             wiring::vision_options({}));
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

TEST_CASE("vision stage: a frame paired with a second scan reuses the regions that did not move",
          "[daemon][vision][reuse]") {
  const config::CalibrationSettings calibration;
  const cv::Size size(752, 480);
  auto detector = std::make_unique<vision::VisionDetector>(
      vision::CameraModel(calibration, size), vision::default_people_model(), wiring::vision_options({}));
  // A second detector of the same settings, never reusing anything: what each result must be.
  const vision::VisionDetector reference(vision::CameraModel(calibration, size), vision::default_people_model(),
                                         wiring::vision_options({}));
  daemon::VisionStage stage(std::move(detector), calibration, 1);

  Frame frame = textured_frame(size, 7, 5);
  frame.host_ns = 1'000'000'000;
  cv::Mat pixels(size, CV_8UC1, frame.pixels.data());

  const auto cluster_at = [](double x, double y) {
    return laser::LaserDetection{laser::make_cluster({0, 1, 2}, {{x, y - 0.15}, {x - 0.05, y}, {x, y + 0.15}}), 1.0, 0.9};
  };
  const auto expected = [&](const std::vector<laser::LaserDetection>& detections) {
    vision::RoiWorkspace ws;
    std::vector<std::optional<double>> p;
    for (const auto& d : detections) p.push_back(reference.classify(pixels, d.cluster, ws).p_camera);
    return p;
  };

  // A scan: three clusters in view, one behind the camera.
  std::vector<laser::LaserDetection> first{cluster_at(4.0, -1.0), cluster_at(6.0, 0.5), cluster_at(9.0, 1.0),
                                           cluster_at(-3.0, 0.0)};
  std::vector<std::optional<double>> p(first.size());
  stage.classify(frame, first, p);
  CHECK(p == expected(first));
  CHECK_FALSE(p[3].has_value());
  CHECK(stage.regions_reused() == 0);

  // The next scan on the same frame: two clusters where they were, one moved by 20 cm, and a new one.
  std::vector<laser::LaserDetection> second{cluster_at(6.0, 0.5), cluster_at(4.0, -1.2), cluster_at(9.0, 1.0),
                                            cluster_at(5.0, 2.0)};
  p.assign(second.size(), std::nullopt);
  stage.classify(frame, second, p);
  CHECK(p == expected(second));
  CHECK(stage.regions_reused() == 2);

  // The next frame: nothing is reused, even where the regions are the same.
  frame.seq = 8;
  frame.host_ns += 33'333'333;
  cv::GaussianBlur(pixels, pixels, {0, 0}, 1.0);
  p.assign(second.size(), std::nullopt);
  stage.classify(frame, second, p);
  CHECK(p == expected(second));
  CHECK(stage.regions_reused() == 2);
}

TEST_CASE("vision stage: the laser's half runs beside it on the calling thread, once, and changes no result",
          "[daemon][vision][threads]") {
  const config::CalibrationSettings calibration;
  const cv::Size size(752, 480);
  const auto detector = [&] {
    return std::make_unique<vision::VisionDetector>(
        vision::CameraModel(calibration, size), vision::default_people_model(), wiring::vision_options({}));
  };
  daemon::VisionStage stage(detector(), calibration, 1);
  daemon::VisionStage reference(detector(), calibration, 0);

  const Frame frame = textured_frame(size, 3, 11);

  std::vector<laser::LaserDetection> detections;
  for (const double x : {3.0, 4.5, 6.0, 8.0})
    detections.push_back(
        {laser::make_cluster({0, 1, 2}, {{x, -0.15}, {x - 0.05, 0.0}, {x, 0.15}}), 0.0, 0.0});
  std::vector<std::optional<double>> expected(detections.size());
  reference.classify(frame, detections, expected);
  REQUIRE(std::all_of(expected.begin(), expected.end(), [](const auto& p) { return p.has_value(); }));

  // What the laser's half does: it writes every detection's score and probability while the
  // helper reads their clusters (ThreadSanitizer watches this).
  int runs = 0;
  std::thread::id ran_on;
  const std::function<void()> score_laser = [&] {
    ++runs;
    ran_on = std::this_thread::get_id();
    for (auto& d : detections) {
      d.score = 2.0;
      d.probability = 0.88;
    }
  };
  std::vector<std::optional<double>> p(detections.size());
  stage.classify_alongside(frame, detections, p, score_laser);
  CHECK(runs == 1);
  CHECK(ran_on == std::this_thread::get_id());
  CHECK(p == expected);
  CHECK(
      std::all_of(detections.begin(), detections.end(), [](const auto& d) { return d.probability == 0.88; }));
  CHECK(stage.regions().size() == detections.size());

  SECTION("a scan without clusters still runs the laser's half") {
    stage.classify_alongside(frame, {}, {}, score_laser);
    CHECK(runs == 2);
  }
  SECTION("a frame of a size the stage refuses still runs the laser's half, and gives no P_camera") {
    Frame odd = frame;
    odd.width = 700;
    odd.height = 400;
    odd.stride = 700;
    odd.pixels.assign(700 * 400, 128);
    p.assign(detections.size(), std::nullopt);
    stage.classify_alongside(odd, detections, p, score_laser);
    CHECK(runs == 2);
    CHECK(std::none_of(p.begin(), p.end(), [](const auto& v) { return v.has_value(); }));
  }
  SECTION("a laser's half that throws is rethrown once the helpers are done, and the stage goes on") {
    const std::function<void()> failing = [] { throw std::runtime_error("the laser's half failed"); };
    p.assign(detections.size(), std::nullopt);
    CHECK_THROWS_WITH(stage.classify_alongside(frame, detections, p, failing), "the laser's half failed");
    p.assign(detections.size(), std::nullopt);
    stage.classify_alongside(frame, detections, p, score_laser);
    CHECK(runs == 2);
    CHECK(p == expected);
  }
}
