// The adaptive method on HogBlockGrid against the implementation it replaced: the same pyramid
// (Algorithm 2), each level scored by cv::HOGDescriptor::detect. Kept here, as it was, as the
// reference: the decisions and P_camera of the module must not move.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "synthetic_fixture.hpp"
#include "ugvwatch/vision/binomial_rule.hpp"
#include "ugvwatch/vision/vision_detector.hpp"
#include "vision/paper_frame.hpp"

using namespace ugvwatch;
using namespace ugvwatch::vision;

namespace {

// AdaptiveRoiClassifier::classify as it was, every level scored by OpenCV's detect().
RoiDecision reference_adaptive(const cv::HOGDescriptor& hog, const SvmModel& model, const AdaptiveParams& params,
                               const cv::Mat& region, double px_per_m_x, double px_per_m_y) {
  const double window_w = hog_window_size.width;
  const double window_h = hog_window_size.height;
  double scale_x = std::min(1.0, window_w / (params.min_window.width_m * px_per_m_x));
  double scale_y = std::min(1.0, window_h / (params.min_window.height_m * px_per_m_y));
  RoiDecision decision;
  cv::Mat base_storage;
  cv::Mat level_storage;
  const cv::Mat* base = &region;
  double max_p = 0.0;
  double min_p = 1.0;
  while (true) {
    const cv::Size level_size(static_cast<int>(std::lround(region.cols * scale_x)),
                              static_cast<int>(std::lround(region.rows * scale_y)));
    if (level_size.width < hog_window_size.width || level_size.height < hog_window_size.height) break;
    const double covers_w = window_w * region.cols / (level_size.width * px_per_m_x);
    const double covers_h = window_h * region.rows / (level_size.height * px_per_m_y);
    if (covers_w > params.region.width_m + 1e-6 || covers_h > params.region.height_m + 1e-6) break;
    const cv::Mat* level = &region;
    if (decision.levels == 0) {
      if (level_size != region.size()) {
        const bool shrinking = level_size.width <= region.cols && level_size.height <= region.rows;
        cv::resize(region, base_storage, level_size, 0.0, 0.0, shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
        level = &base_storage;
      }
      base = level;
    } else {
      cv::resize(*base, level_storage, level_size, 0.0, 0.0, cv::INTER_LINEAR);
      level = &level_storage;
    }
    const int stride = params.stride_px;
    const cv::Size grid(hog_window_size.width + (level->cols - hog_window_size.width) / stride * stride,
                        hog_window_size.height + (level->rows - hog_window_size.height) / stride * stride);
    const cv::Rect centred((level->cols - grid.width) / 2, (level->rows - grid.height) / 2, grid.width,
                           grid.height);
    std::vector<cv::Point> locations;
    std::vector<double> scores;
    hog.detect((*level)(centred), locations, scores, -std::numeric_limits<double>::max(), cv::Size(stride, stride),
               cv::Size(0, 0));
    for (const double s : scores) {
      const double p = model.probability(s);
      max_p = std::max(max_p, p);
      min_p = std::min(min_p, p);
      if (s > 0.0) ++decision.positive_windows;
    }
    decision.windows += static_cast<int>(scores.size());
    ++decision.levels;
    scale_x /= params.scale_factor;
    scale_y /= params.scale_factor;
  }
  if (decision.windows == 0) return decision;
  decision.evaluated = true;
  decision.threshold = binomial_threshold(decision.windows, model.true_negative_rate, params.probability_threshold);
  decision.positive = decision.positive_windows > decision.threshold;
  decision.probability = decision.positive ? max_p : min_p;
  return decision;
}

}  // namespace

TEST_CASE("vision: the block-grid HOG keeps the decisions and P_camera of OpenCV's detect on semi-synthetic frames",
          "[vision][semi_synthetic][equivalence]") {
  const CameraModel camera(vision::CameraGeometry{}, testing::kPaperFrameSize);
  const synthesis::FrameSynthesizer synth(camera, vision_test::sprite_library(), vision_test::backgrounds());
  const VisionOptions options;
  const VisionDetector detector(camera, default_people_model(), options);
  cv::HOGDescriptor hog = make_paper_hog();
  {
    std::vector<float> svm(detector.classifier().model().weights);
    svm.push_back(static_cast<float>(detector.classifier().model().bias));
    hog.setSVMDetector(svm);
  }
  RoiWorkspace ws;
  cv::Mat frame;
  cv::Mat region;
  int compared = 0;
  int same_decision = 0;
  int positives = 0;
  int padded = 0;
  double largest_dp = 0.0;
  // Frames of two or three people between 4 and 15 m, level and pitched, with the clusters of
  // people and of objects that are not (the background where a person would stand).
  for (int k = 0; k < 60; ++k) {
    std::vector<synthesis::SyntheticPerson> people;
    const int count = 2 + k % 2;
    for (int i = 0; i < count; ++i) {
      synthesis::SyntheticPerson p;
      p.x_m = 4.0 + std::fmod(2.7 * k + 3.9 * i, 11.0);
      p.y_m = std::fmod(1.3 * k + 2.1 * i, 6.0) - 3.0;
      p.height_m = 1.6 + 0.05 * ((k + i) % 6);
      p.sprite = std::size_t(k * 3 + i * 11);
      p.mirrored = (k + i) % 2 == 1;
      people.push_back(p);
    }
    synthesis::FrameConditions conditions;
    conditions.pitch_rad = ((k % 5) - 2) * 1.5 * testing::kDegree;
    conditions.seed = std::uint64_t(k) + 11;
    conditions.gain = 0.85 + 0.05 * (k % 6);
    conditions.blur_sigma = k % 4 == 0 ? 0.8 : 0.0;
    synth.render(people, std::size_t(k), conditions, frame);
    std::vector<laser::Cluster> clusters;
    for (const auto& p : people) clusters.push_back(synthesis::person_cluster(p, conditions.pitch_rad));
    for (const auto& p : people) {
      synthesis::SyntheticPerson empty = p;
      empty.y_m = -p.y_m + 0.7;  // mirrored across the axis, usually where nobody stands
      clusters.push_back(synthesis::person_cluster(empty, conditions.pitch_rad));
    }
    for (const auto& cluster : clusters) {
      const ClusterVision ours = detector.classify(frame, cluster, ws);
      if (!ours.seen()) continue;
      // The region as the detector cut it, classified by the reference.
      REQUIRE(extract_region(frame, ours.roi, region) == Visibility::seen);
      if (ours.roi != (ours.roi & cv::Rect(0, 0, frame.cols, frame.rows))) ++padded;
      const double px_per_m_x = ours.roi.width / options.adaptive.region.width_m;
      const double px_per_m_y = ours.roi.height / options.adaptive.region.height_m;
      const RoiDecision reference = reference_adaptive(hog, detector.classifier().model(), options.adaptive, region,
                                                       px_per_m_x, px_per_m_y);
      REQUIRE(reference.evaluated);
      // The pyramid itself is unchanged: the same levels and windows.
      CHECK(ours.decision.levels == reference.levels);
      CHECK(ours.decision.windows == reference.windows);
      ++compared;
      if (ours.positive == reference.positive) ++same_decision;
      if (reference.positive) ++positives;
      largest_dp = std::max(largest_dp, std::abs(*ours.p_camera - reference.probability));
    }
  }
  INFO(compared << " clusters compared, " << same_decision << " with the same decision, " << positives
                << " positive by the reference, " << padded << " padded at the border; largest |dP| "
                << largest_dp);
  // Enough of both classes for the comparison to mean something.
  REQUIRE(compared >= 150);
  REQUIRE(positives >= 30);
  REQUIRE(compared - positives >= 30);
  CHECK(same_decision >= 0.99 * compared);
  CHECK(largest_dp <= 0.01);
}
