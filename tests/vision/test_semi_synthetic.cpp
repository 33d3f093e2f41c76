#include <catch2/catch.hpp>
#include <cmath>

#include "synthetic_fixture.hpp"
#include "ugvwatch/vision/vision_detector.hpp"
#include "ugvwatch/wiring/vision_options.hpp"
#include "vision/paper_frame.hpp"

using namespace ugvwatch;
using namespace ugvwatch::vision;

namespace {

struct Recall {
  int hits = 0;
  int seen = 0;
  [[nodiscard]] double rate() const { return seen == 0 ? 0.0 : double(hits) / seen; }
};

// One person per frame at 5..9 m, a spread of bearings, sprites, heights and backgrounds.
Recall recall_of(config::RoiMethod method, double pitch_rad, bool with_person) {
  const CameraModel camera(config::CalibrationSettings{}, testing::kPaperFrameSize);
  const synthesis::FrameSynthesizer synth(camera, vision_test::sprite_library(), vision_test::backgrounds());
  VisionOptions options;
  options.method = method;
  const VisionDetector detector(camera, default_people_model(), options);
  RoiWorkspace ws;
  cv::Mat frame;
  Recall recall;
  for (int k = 0; k < 30; ++k) {
    synthesis::SyntheticPerson person;
    person.x_m = 5.0 + k % 5;
    person.y_m = ((k * 7) % 5 - 2) * 0.5;
    person.sprite = std::size_t(k) * 5;
    person.height_m = 1.65 + 0.05 * (k % 4);
    person.mirrored = k % 2 == 1;
    synthesis::FrameConditions conditions;
    conditions.pitch_rad = pitch_rad;
    conditions.seed = std::uint64_t(k) + 1;
    conditions.gain = 0.9 + 0.05 * (k % 5);
    conditions.blur_sigma = k % 3 == 0 ? 0.8 : 0.0;
    if (with_person) {
      synth.render({&person, 1}, std::size_t(k), conditions, frame);
    } else {
      synth.render({}, std::size_t(k), conditions, frame);
    }
    const auto result = detector.classify(frame, synthesis::person_cluster(person, pitch_rad), ws);
    if (!result.seen()) continue;
    ++recall.seen;
    if (result.positive) ++recall.hits;
  }
  return recall;
}

}  // namespace

TEST_CASE("vision: with a level platform both methods find the person", "[vision][semi_synthetic]") {
  const Recall fixed = recall_of(config::RoiMethod::fixed, 0.0, true);
  const Recall adaptive = recall_of(config::RoiMethod::adaptive, 0.0, true);
  INFO("fixed " << fixed.hits << "/" << fixed.seen << ", adaptive " << adaptive.hits << "/" << adaptive.seen);
  REQUIRE(fixed.seen == 30);
  REQUIRE(adaptive.seen == 30);
  CHECK(fixed.rate() >= 0.5);
  CHECK(adaptive.rate() >= 0.5);
}

TEST_CASE("vision: pitched by 3 degrees the fixed window misses, the adaptive method finds",
          "[vision][semi_synthetic]") {
  for (const double pitch : {3.0 * testing::kDegree, -3.0 * testing::kDegree}) {
    const Recall fixed = recall_of(config::RoiMethod::fixed, pitch, true);
    const Recall adaptive = recall_of(config::RoiMethod::adaptive, pitch, true);
    INFO("pitch " << pitch / testing::kDegree << " deg: fixed " << fixed.hits << "/" << fixed.seen
                  << ", adaptive " << adaptive.hits << "/" << adaptive.seen);
    CHECK(fixed.rate() <= 0.15);
    CHECK(adaptive.rate() >= fixed.rate() + 0.2);
  }
}

TEST_CASE("vision: regions without a person are rarely called positive", "[vision][semi_synthetic]") {
  const Recall adaptive = recall_of(config::RoiMethod::adaptive, 0.0, false);
  const Recall pitched = recall_of(config::RoiMethod::adaptive, 3.0 * testing::kDegree, false);
  INFO("false positives: level " << adaptive.hits << "/" << adaptive.seen << ", pitched " << pitched.hits
                                 << "/" << pitched.seen);
  CHECK(adaptive.rate() <= 0.1);
  CHECK(pitched.rate() <= 0.1);
}

TEST_CASE("vision: the detector reports unseen clusters without P_camera and checks the frame",
          "[vision][detector]") {
  const CameraModel camera(config::CalibrationSettings{}, testing::kPaperFrameSize);
  const VisionDetector detector(camera, default_people_model(), wiring::vision_options({}));
  const cv::Mat frame(testing::kPaperFrameSize, CV_8UC1, cv::Scalar(90));
  RoiWorkspace ws;
  std::vector<laser::Cluster> clusters{
      laser::make_cluster({0}, {{-4.0, 0.0}}), laser::make_cluster({0}, {{5.0, 6.0}}),
      laser::make_cluster({0}, {{25.0, 0.0}}), laser::make_cluster({0}, {{8.0, 0.0}}),
      laser::make_cluster({0}, {{1.0, 0.0}})};
  std::vector<ClusterVision> out;
  detector.classify_all(frame, clusters, out, ws);
  REQUIRE(out.size() == 5);
  CHECK(out[0].visibility == Visibility::behind_camera);
  CHECK(out[1].visibility == Visibility::outside_image);
  CHECK(out[2].visibility == Visibility::too_far);
  // At 1 m the 3.0 m region is 1994 px high: less than half of it is in the image.
  CHECK(out[4].visibility == Visibility::cut_by_border);
  for (const std::size_t i : {0, 1, 2, 4}) CHECK_FALSE(out[i].p_camera.has_value());
  REQUIRE(out[3].seen());
  REQUIRE(out[3].p_camera.has_value());
  CHECK_FALSE(out[3].positive);  // a flat grey frame has no person
  CHECK(out[3].decision.windows == 78);
  const cv::Mat colour(testing::kPaperFrameSize, CV_8UC3);
  CHECK_THROWS_AS(detector.classify(colour, clusters[3], ws), std::invalid_argument);
  config::VisionSettings odd;
  odd.window_px = {96, 48};
  CHECK_THROWS_WITH(wiring::vision_options(odd), Catch::Contains("window_px"));
}
