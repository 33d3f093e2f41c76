// Classification of one region of interest: the paper's adaptive pyramid search (Algorithm 2) and
// the fixed single-window method it is compared with (section 7.3).
#pragma once

#include <array>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <vector>

#include "ugvwatch/vision/hog_classifier.hpp"
#include "ugvwatch/vision/roi.hpp"

namespace ugvwatch::vision {

struct AdaptiveParams {
  MetricSize region = adaptive_region_size;  // the largest scale the window reaches
  MetricSize min_window{2.0, 1.0};           // the smallest metric size worth probing
  int stride_px = 8;
  double scale_factor = 1.1;            // F
  double probability_threshold = 0.01;  // T_P
};

// Throws std::invalid_argument naming the parameter out of range.
void validate(const AdaptiveParams& params);

// A detection window the SVM called positive, in the pixels of the region image.
struct PositiveWindow {
  cv::Rect2f box;
  double score = 0.0;
};

struct RoiDecision {
  // The strongest positive windows are kept for a viewer (docs/view.md); a fixed number, so that
  // no cycle allocates for them.
  static constexpr std::size_t kKeptWindows = 8;

  bool evaluated = false;  // false: no window fitted (the region is smaller than one window)
  bool positive = false;
  double probability = 0.0;  // P_out: max of the window probabilities if positive, else their min
  int windows = 0;           // n
  int positive_windows = 0;  // windows with SVM score > 0
  int threshold = 0;         // k_thr
  int levels = 0;            // pyramid levels scanned
  std::array<PositiveWindow, kKeptWindows> kept{};  // the strongest positives, in no order
  std::size_t kept_count = 0;

  // Keeps `window` if there is room, or if it is stronger than the weakest kept.
  void keep(const PositiveWindow& window);
};

// Scratch memory of one thread; reused between calls so that steady operation does not allocate.
struct RoiWorkspace {
  cv::Mat region;
  cv::Mat base;  // first pyramid level, a view of base_pixels
  cv::Mat level;  // the current level, a view of level_pixels
  // The levels' pixels: each level is smaller than the first, so storage grown to the largest
  // first level serves every later one without allocating (a cv::Mat of another size would).
  std::vector<unsigned char> base_pixels;
  std::vector<unsigned char> level_pixels;
  HogBlockGrid blocks;
  std::vector<WindowScore> scores;
};

// Algorithm 2. The region image covers params.region metres at px_per_m pixels per metre. If the
// 64 x 128 window covers less than min_window there, the region is first scaled down until it
// covers exactly min_window; then each level is scanned every stride_px pixels and scaled down by F
// while the window covers no more than the region. k_thr comes from binomial_threshold(n, p, T_P).
class AdaptiveRoiClassifier {
 public:
  // `classifier` must outlive this object.
  AdaptiveRoiClassifier(const HogClassifier& classifier, AdaptiveParams params);

  [[nodiscard]] RoiDecision classify(const cv::Mat& region, double px_per_m_x, double px_per_m_y,
                                     RoiWorkspace& workspace) const;
  [[nodiscard]] const AdaptiveParams& params() const { return params_; }

 private:
  const HogClassifier& classifier_;
  AdaptiveParams params_;
};

// The fixed method: the whole region resized to one 64 x 128 window, whose SVM score gives the
// class and whose Platt probability is P_out.
[[nodiscard]] RoiDecision classify_fixed_window(const HogClassifier& classifier, const cv::Mat& region,
                                                RoiWorkspace& workspace);

}  // namespace ugvwatch::vision
