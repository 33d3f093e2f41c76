// The paper's HOG (section 5.1: 64 x 128 window, 8 x 8 cells, 16 x 16 blocks moved by 8 px, nine
// orientation bins: 3780 values) scored by a linear SVM (section 5.2).
#pragma once

#include <cstddef>
#include <opencv2/core/mat.hpp>
#include <opencv2/objdetect.hpp>
#include <vector>

#include "ugvwatch/vision/hog_block_grid.hpp"
#include "ugvwatch/vision/svm_model.hpp"

namespace ugvwatch::vision {

inline const cv::Size hog_window_size{64, 128};  // width, height (cv::Size is not a literal type)
inline constexpr int hog_bins = 9;
inline constexpr std::size_t hog_descriptor_size = 3780;  // 7 x 15 blocks x 4 cells x 9 bins

// cv::HOGDescriptor with exactly the paper's parameters (which are also OpenCV's defaults).
[[nodiscard]] cv::HOGDescriptor make_paper_hog();

// One window's score and its calibrated probability.
struct WindowScore {
  cv::Point top_left;  // in the image that was scanned
  double score = 0.0;
};

class HogClassifier {
 public:
  // Throws std::invalid_argument if the model is not valid (validate()).
  explicit HogClassifier(SvmModel model);

  // The 3780 HOG values of a 64 x 128 8-bit window (other sizes: std::invalid_argument).
  void describe(const cv::Mat& window, std::vector<float>& descriptor) const;
  // SVM score of one 64 x 128 window.
  [[nodiscard]] double score(const cv::Mat& window) const;

  // Scores every window position of `image` (8-bit, at least 64 x 128) on a grid of `stride` px,
  // row by row from the top left. The image's blocks are computed once into `blocks`
  // (HogBlockGrid: the numbers of cv::HOGDescriptor) and each window's score is the dot product of
  // the 105 blocks it covers with the weights, 15 rows of 7 consecutive blocks. Thread-safe
  // (const) with one `blocks` per thread; `blocks` and `out` keep their storage, so that scoring
  // allocates nothing once they have seen the largest image.
  void score_windows(const cv::Mat& image, int stride, HogBlockGrid& blocks, std::vector<WindowScore>& out) const;
  // The same with blocks of its own (allocates), for callers outside the detection path.
  void score_windows(const cv::Mat& image, int stride, std::vector<WindowScore>& out) const;

  [[nodiscard]] double probability(double score) const { return model_.probability(score); }
  [[nodiscard]] const SvmModel& model() const { return model_; }

 private:
  SvmModel model_;
  cv::HOGDescriptor hog_;
  // The weights in the order the blocks of a window are read: row of blocks by row of blocks,
  // 7 blocks a row, each block's values as HogBlockGrid stores them (cv::HOGDescriptor orders a
  // descriptor column of blocks by column, and a block's cells column by column).
  std::vector<float> window_weights_;
};

}  // namespace ugvwatch::vision
