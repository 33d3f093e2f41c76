#include "ugvwatch/vision/hog_classifier.hpp"

#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace ugvwatch::vision {
namespace {

constexpr int window_blocks_x = 7;   // (64 - 16) / 8 + 1
constexpr int window_blocks_y = 15;  // (128 - 16) / 8 + 1
constexpr int window_row_values = window_blocks_x * hog_block_values;

}  // namespace

cv::HOGDescriptor make_paper_hog() {
  return cv::HOGDescriptor(hog_window_size, cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), hog_bins);
}

HogClassifier::HogClassifier(SvmModel model) : model_(std::move(model)), hog_(make_paper_hog()) {
  validate(model_);
  // detect() adds the element after the weights as the SVM's bias.
  std::vector<float> detector(model_.weights);
  detector.push_back(static_cast<float>(model_.bias));
  hog_.setSVMDetector(detector);
  window_weights_.resize(hog_descriptor_size);
  for (int bx = 0; bx < window_blocks_x; ++bx)
    for (int by = 0; by < window_blocks_y; ++by)
      for (int cell_x = 0; cell_x < 2; ++cell_x)
        for (int cell_y = 0; cell_y < 2; ++cell_y)
          for (int bin = 0; bin < hog_bins; ++bin) {
            const int opencv = ((bx * window_blocks_y + by) * 4 + cell_x * 2 + cell_y) * hog_bins + bin;
            const int ours = by * window_row_values + bx * hog_block_values + (cell_y * 2 + cell_x) * hog_bins + bin;
            window_weights_[std::size_t(ours)] = model_.weights[std::size_t(opencv)];
          }
}

void HogClassifier::describe(const cv::Mat& window, std::vector<float>& descriptor) const {
  if (window.size() != hog_window_size || window.depth() != CV_8U)
    throw std::invalid_argument("HOG window must be an 8-bit 64 x 128 image, got " +
                                std::to_string(window.cols) + " x " + std::to_string(window.rows));
  hog_.compute(window, descriptor);
}

double HogClassifier::score(const cv::Mat& window) const {
  std::vector<float> descriptor;
  describe(window, descriptor);
  // The dot product in double: 3780 float terms would lose the small margins near zero.
  double s = model_.bias;
  for (std::size_t i = 0; i < descriptor.size(); ++i) s += double(descriptor[i]) * double(model_.weights[i]);
  return s;
}

void HogClassifier::score_windows(const cv::Mat& image, int stride, HogBlockGrid& blocks,
                                  std::vector<WindowScore>& out) const {
  out.clear();
  if (stride <= 0 || stride % hog_cell_px != 0)
    throw std::invalid_argument("window stride must be a positive multiple of 8");
  if (image.depth() != CV_8U || image.channels() != 1)
    throw std::invalid_argument("score_windows needs an 8-bit one-channel image");
  if (image.cols < hog_window_size.width || image.rows < hog_window_size.height) return;
  blocks.compute(image);
  const int step = stride / hog_cell_px;  // in blocks
  const int columns = (image.cols - hog_window_size.width) / stride + 1;
  const int rows = (image.rows - hog_window_size.height) / stride + 1;
  using WindowRow = Eigen::Matrix<float, window_row_values, 1>;
  for (int wy = 0; wy < rows; ++wy) {
    for (int wx = 0; wx < columns; ++wx) {
      // Each row's dot product in float (vectorised), the 15 of them summed in double, as
      // cv::HOGDescriptor::detect sums per block.
      double s = model_.bias;
      for (int by = 0; by < window_blocks_y; ++by) {
        const Eigen::Map<const WindowRow> values(blocks.block(wx * step, wy * step + by));
        const Eigen::Map<const WindowRow> weights(window_weights_.data() + by * window_row_values);
        s += static_cast<double>(values.dot(weights));
      }
      out.push_back({cv::Point(wx * stride, wy * stride), s});
    }
  }
}

void HogClassifier::score_windows(const cv::Mat& image, int stride, std::vector<WindowScore>& out) const {
  HogBlockGrid blocks;
  score_windows(image, stride, blocks, out);
}

}  // namespace ugvwatch::vision
