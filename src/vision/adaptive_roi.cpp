#include "ugvwatch/vision/adaptive_roi.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "ugvwatch/vision/binomial_rule.hpp"

namespace ugvwatch::vision {
namespace {

// Metric comparisons of the pyramid loop allow for the rounding of level sizes to whole pixels.
constexpr double metric_tolerance = 1e-6;

void resize_into(const cv::Mat& source, cv::Size size, cv::Mat& out) {
  const bool shrinking = size.width <= source.cols && size.height <= source.rows;
  cv::resize(source, out, size, 0.0, 0.0, shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
}

// `view` becomes a `size` image over `pixels`, which grows only when it is too small: cv::resize
// into a cv::Mat of exactly that size writes into it instead of allocating one.
cv::Mat& view_of(std::vector<unsigned char>& pixels, cv::Size size, cv::Mat& view) {
  const auto needed = static_cast<std::size_t>(size.area());
  if (pixels.size() < needed) pixels.resize(needed);
  view = cv::Mat(size, CV_8UC1, pixels.data());
  return view;
}

}  // namespace

void validate(const AdaptiveParams& p) {
  if (!(p.region.height_m > 0.0 && p.region.width_m > 0.0))
    throw std::invalid_argument("vision.roi: both sizes must be positive");
  if (!(p.min_window.height_m > 0.0 && p.min_window.width_m > 0.0))
    throw std::invalid_argument("vision.min_window: both sizes must be positive");
  if (p.min_window.height_m > p.region.height_m || p.min_window.width_m > p.region.width_m)
    throw std::invalid_argument("vision.min_window must fit in vision.roi");
  if (p.stride_px <= 0 || p.stride_px % 8 != 0)
    throw std::invalid_argument("vision.stride_px must be a positive multiple of 8");
  if (!(p.scale_factor > 1.0) || !std::isfinite(p.scale_factor))
    throw std::invalid_argument("vision.scale_factor must be > 1");
  if (!(p.probability_threshold > 0.0 && p.probability_threshold < 1.0))
    throw std::invalid_argument("vision.probability_threshold must lie in (0, 1)");
}

AdaptiveRoiClassifier::AdaptiveRoiClassifier(const HogClassifier& classifier, AdaptiveParams params)
    : classifier_(classifier), params_(params) {
  validate(params_);
}

RoiDecision AdaptiveRoiClassifier::classify(const cv::Mat& region, double px_per_m_x, double px_per_m_y,
                                            RoiWorkspace& ws) const {
  if (!(px_per_m_x > 0.0 && px_per_m_y > 0.0)) throw std::invalid_argument("region scale must be positive");
  const double window_w = hog_window_size.width;
  const double window_h = hog_window_size.height;
  // Initialisation: no window smaller than min_window is worth scoring, so shrink the region until
  // the window covers min_window (never enlarge it: that would invent detail).
  double scale_x = std::min(1.0, window_w / (params_.min_window.width_m * px_per_m_x));
  double scale_y = std::min(1.0, window_h / (params_.min_window.height_m * px_per_m_y));

  RoiDecision decision;
  const cv::Mat* base = &region;
  double max_p = 0.0;
  double min_p = 1.0;
  while (true) {
    const cv::Size level_size(static_cast<int>(std::lround(region.cols * scale_x)),
                              static_cast<int>(std::lround(region.rows * scale_y)));
    if (level_size.width < hog_window_size.width || level_size.height < hog_window_size.height) break;
    // What the window covers at this level, from the level's actual (rounded) size.
    const double covers_w = window_w * region.cols / (level_size.width * px_per_m_x);
    const double covers_h = window_h * region.rows / (level_size.height * px_per_m_y);
    if (covers_w > params_.region.width_m + metric_tolerance ||
        covers_h > params_.region.height_m + metric_tolerance)
      break;
    // The first level comes from the region itself (area averaging for the large initial
    // shrink); later ones, each only F smaller, from the first level: far fewer pixels to read.
    const cv::Mat* level = &region;
    if (decision.levels == 0) {
      if (level_size != region.size()) {
        resize_into(region, level_size, view_of(ws.base_pixels, level_size, ws.base));
        level = &ws.base;
      }
      base = level;
    } else {
      cv::resize(*base, view_of(ws.level_pixels, level_size, ws.level), level_size, 0.0, 0.0, cv::INTER_LINEAR);
      level = &ws.level;
    }
    // The window grid leaves a remainder of up to stride - 1 px; centre the grid so that the
    // region's top and bottom are probed alike (a pitch shifts the person either way).
    const int stride = params_.stride_px;
    const cv::Size grid(hog_window_size.width + (level->cols - hog_window_size.width) / stride * stride,
                        hog_window_size.height + (level->rows - hog_window_size.height) / stride * stride);
    const cv::Rect centred((level->cols - grid.width) / 2, (level->rows - grid.height) / 2, grid.width,
                           grid.height);
    classifier_.score_windows((*level)(centred), stride, ws.blocks, ws.scores);
    // A window of this level, back in the region's pixels.
    const float to_region_x = static_cast<float>(region.cols) / static_cast<float>(level->cols);
    const float to_region_y = static_cast<float>(region.rows) / static_cast<float>(level->rows);
    for (const auto& w : ws.scores) {
      const double p = classifier_.probability(w.score);
      max_p = std::max(max_p, p);
      min_p = std::min(min_p, p);
      if (w.score <= 0.0) continue;
      ++decision.positive_windows;
      decision.keep({cv::Rect2f(static_cast<float>(centred.x + w.top_left.x) * to_region_x,
                                static_cast<float>(centred.y + w.top_left.y) * to_region_y,
                                static_cast<float>(hog_window_size.width) * to_region_x,
                                static_cast<float>(hog_window_size.height) * to_region_y),
                     w.score});
    }
    decision.windows += static_cast<int>(ws.scores.size());
    ++decision.levels;
    scale_x /= params_.scale_factor;
    scale_y /= params_.scale_factor;
  }
  if (decision.windows == 0) return decision;
  decision.evaluated = true;
  decision.threshold = binomial_threshold(decision.windows, classifier_.model().true_negative_rate,
                                          params_.probability_threshold);
  decision.positive = decision.positive_windows > decision.threshold;
  decision.probability = decision.positive ? max_p : min_p;
  return decision;
}

void RoiDecision::keep(const PositiveWindow& window) {
  if (kept_count < kept.size()) {
    kept[kept_count++] = window;
    return;
  }
  auto* weakest =
      std::min_element(kept.begin(), kept.end(),
                       [](const PositiveWindow& a, const PositiveWindow& b) { return a.score < b.score; });
  if (window.score > weakest->score) *weakest = window;
}

RoiDecision classify_fixed_window(const HogClassifier& classifier, const cv::Mat& region, RoiWorkspace& ws) {
  RoiDecision decision;
  if (region.empty()) return decision;
  const cv::Mat* window = &region;
  if (region.size() != hog_window_size) {
    resize_into(region, hog_window_size, ws.level);
    window = &ws.level;
  }
  const double score = classifier.score(*window);
  decision.evaluated = true;
  decision.windows = 1;
  decision.levels = 1;
  decision.positive = score > 0.0;
  decision.positive_windows = decision.positive ? 1 : 0;
  if (decision.positive)
    decision.keep(
        {cv::Rect2f(0.0F, 0.0F, static_cast<float>(region.cols), static_cast<float>(region.rows)), score});
  decision.threshold = 0;
  decision.probability = classifier.probability(score);
  return decision;
}

}  // namespace ugvwatch::vision
