#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

#include "ugvwatch/vision/adaptive_roi.hpp"
#include "ugvwatch/vision/binomial_rule.hpp"

using namespace ugvwatch::vision;

namespace {

// A model that scores every window `bias`, whatever it sees.
SvmModel constant_model(double bias) {
  SvmModel model;
  model.weights.assign(hog_descriptor_size, 0.0f);
  model.bias = bias;
  model.platt = {-1.0, 0.0};
  model.true_negative_rate = 0.99;
  return model;
}

cv::Mat noise_image(cv::Size size) {
  cv::Mat image(size, CV_8UC1);
  cv::RNG rng(3);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  return image;
}

}  // namespace

TEST_CASE("vision: the adaptive pyramid scans from 2.0 x 1.0 m windows up to 3.0 x 1.5 m",
          "[vision][adaptive]") {
  const HogClassifier positive(constant_model(1.0));
  const AdaptiveRoiClassifier adaptive(positive, AdaptiveParams{});
  RoiWorkspace ws;
  // A 3.0 x 1.5 m region of 192 x 96 px (64 px/m): the window covers exactly 2.0 x 1.0 m. Levels,
  // by hand, with sizes rounded and F = 1.1:
  //   192 x 96  -> 9 rows x 5 columns = 45 windows      174.5 -> 175 x 87 -> 6 x 3 = 18
  //   158.7 -> 159 x 79 -> 4 x 2 = 8                    144.3 -> 144 x 72 -> 3 x 2 = 6
  //   131.1 -> 131 x 66 -> 1 x 1 = 1                    119.2 rows: smaller than the window, stop.
  const RoiDecision d = adaptive.classify(noise_image({96, 192}), 64.0, 64.0, ws);
  CHECK(d.evaluated);
  CHECK(d.levels == 5);
  CHECK(d.windows == 45 + 18 + 8 + 6 + 1);
  CHECK(d.positive_windows == d.windows);
  CHECK(d.threshold == binomial_threshold(78, 0.99, 0.01));
  CHECK(d.positive);
  // Positive: P_out is the largest window probability, here 1 / (1 + exp(-1)).
  CHECK(d.probability == Approx(1.0 / (1.0 + std::exp(-1.0))));

  // Twice the resolution: first scaled down to the same 192 x 96, so the same windows.
  const RoiDecision twice = adaptive.classify(noise_image({192, 384}), 128.0, 128.0, ws);
  CHECK(twice.windows == 78);
  CHECK(twice.levels == 5);

  // At the far end the 128 x 64 region is one window of 3.0 x 1.5 m: one level, one window.
  const RoiDecision far = adaptive.classify(noise_image({64, 128}), 64.0 / 1.5, 128.0 / 3.0, ws);
  CHECK(far.windows == 1);
  CHECK(far.levels == 1);
  // Farther still the window would cover more than the region: nothing is evaluated.
  const RoiDecision too_far = adaptive.classify(noise_image({60, 120}), 40.0, 40.0, ws);
  CHECK_FALSE(too_far.evaluated);
}

TEST_CASE("vision: a negative region reports the smallest window probability", "[vision][adaptive]") {
  const HogClassifier negative(constant_model(-1.0));
  const AdaptiveRoiClassifier adaptive(negative, AdaptiveParams{});
  RoiWorkspace ws;
  const RoiDecision d = adaptive.classify(noise_image({96, 192}), 64.0, 64.0, ws);
  CHECK(d.windows == 78);
  CHECK(d.positive_windows == 0);
  CHECK_FALSE(d.positive);
  CHECK(d.probability == Approx(1.0 / (1.0 + std::exp(1.0))));
}

TEST_CASE("vision: the fixed method scores the whole region as one window", "[vision][adaptive]") {
  const HogClassifier positive(constant_model(0.5));
  RoiWorkspace ws;
  const RoiDecision d = classify_fixed_window(positive, noise_image({100, 199}), ws);
  CHECK(d.evaluated);
  CHECK(d.windows == 1);
  CHECK(d.positive);
  CHECK(d.probability == Approx(1.0 / (1.0 + std::exp(-0.5))));
}

TEST_CASE("vision: the strongest positive windows are kept, in the region's pixels, for a viewer",
          "[vision][adaptive]") {
  const HogClassifier positive(constant_model(1.0));
  const AdaptiveRoiClassifier adaptive(positive, AdaptiveParams{});
  RoiWorkspace ws;
  const cv::Size region(96, 192);
  const RoiDecision d = adaptive.classify(noise_image(region), 64.0, 64.0, ws);
  REQUIRE(d.positive_windows == 78);
  REQUIRE(d.kept_count == RoiDecision::kKeptWindows);
  for (std::size_t k = 0; k < d.kept_count; ++k) {
    const auto& box = d.kept[k].box;
    INFO("window " << k << ": " << box.x << ", " << box.y << ", " << box.width << " x " << box.height);
    // A 64 x 128 window, or larger on a scaled-down level, and inside the region.
    CHECK(box.width >= 63.9F);
    CHECK(box.height >= 127.9F);
    CHECK(box.width / box.height == Approx(0.5).epsilon(0.03));
    CHECK(box.x >= 0.0F);
    CHECK(box.y >= 0.0F);
    CHECK(box.x + box.width <= static_cast<float>(region.width) + 0.5F);
    CHECK(box.y + box.height <= static_cast<float>(region.height) + 0.5F);
  }
  // The whole region is the one window of the fixed method; nothing is kept of a negative region.
  const RoiDecision fixed = classify_fixed_window(positive, noise_image({100, 199}), ws);
  REQUIRE(fixed.kept_count == 1);
  CHECK(fixed.kept[0].box == cv::Rect2f(0, 0, 100, 199));
  const HogClassifier negative(constant_model(-1.0));
  CHECK(AdaptiveRoiClassifier(negative, AdaptiveParams{})
            .classify(noise_image(region), 64.0, 64.0, ws)
            .kept_count == 0);
}

TEST_CASE("vision: of more positive windows than are kept, the weakest go", "[vision][adaptive]") {
  RoiDecision d;
  const std::array<double, 12> scores{0.3, 1.2, 0.1, 0.9, 2.0, 0.5, 0.05, 1.5, 0.7, 0.2, 1.1, 0.8};
  for (std::size_t i = 0; i < scores.size(); ++i)
    d.keep({cv::Rect2f(static_cast<float>(i), 0, 64, 128), scores[i]});
  REQUIRE(d.kept_count == RoiDecision::kKeptWindows);
  std::vector<double> kept;
  for (std::size_t k = 0; k < d.kept_count; ++k) kept.push_back(d.kept[k].score);
  std::sort(kept.begin(), kept.end());
  CHECK(kept == std::vector<double>{0.5, 0.7, 0.8, 0.9, 1.1, 1.2, 1.5, 2.0});
}

TEST_CASE("vision: adaptive parameters out of range are refused by name", "[vision][adaptive]") {
  AdaptiveParams p;
  p.scale_factor = 1.0;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("scale_factor"));
  p = {};
  p.stride_px = 12;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("stride_px"));
  p = {};
  p.min_window = {3.5, 1.0};
  CHECK_THROWS_WITH(validate(p), Catch::Contains("min_window"));
}
