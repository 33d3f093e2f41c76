// The paper's HOG of a whole image at once: the normalised histogram of every 16 x 16 block on
// the 8 px grid, computed once, so that each 64 x 128 window on that grid reads the 7 x 15 blocks
// it covers instead of computing them again (neighbouring windows share 90 % of their blocks).
//
// The numbers are those of cv::HOGDescriptor with the paper's parameters (make_paper_hog()): the
// same gradient (centred differences, OpenCV's atan approximation), the same Gaussian weighting
// of a block (sigma 4) and trilinear interpolation into cells and orientation bins, the same
// L2-Hys normalisation; only the order in which float terms are added differs. What differs is
// the work: a pixel's gradient is spread into the block histograms in two separable passes, one
// along its row and one down its column, rather than once per block it lies in.
#pragma once

#include <cstddef>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace ugvwatch::vision {

inline constexpr int hog_cell_px = 8;
inline constexpr int hog_block_px = 16;
// 2 x 2 cells of 9 bins, stored cell row by cell row: value (cell_y * 2 + cell_x) * 9 + bin.
inline constexpr int hog_block_values = 36;

class HogBlockGrid {
 public:
  // Every block of `image` (8-bit, one channel) whose top left lies on the 8 px grid and which
  // fits inside it. At the image's edges the gradient reads the pixel beyond it when `image` is a
  // view into a larger image, and mirrors (BORDER_REFLECT_101) at the larger image's own edges, as
  // cv::HOGDescriptor does. Storage is kept between calls: once it has seen the largest image,
  // computing allocates nothing.
  void compute(const cv::Mat& image);

  [[nodiscard]] int blocks_x() const { return blocks_x_; }
  [[nodiscard]] int blocks_y() const { return blocks_y_; }
  // The block whose top left is (8 * bx, 8 * by); the blocks of one row follow each other, so
  // that the 7 blocks of a window's row are 7 * 36 consecutive values.
  [[nodiscard]] const float* block(int bx, int by) const {
    return blocks_.data() + (static_cast<std::size_t>(by) * blocks_x_ + bx) * hog_block_values;
  }

 private:
  void gradient_row(const unsigned char* row, const unsigned char* above, const unsigned char* below, int width);
  void orientation_row(int width);
  void spread_row(int y);

  int blocks_x_ = 0;
  int blocks_y_ = 0;
  std::vector<float> blocks_;
  // One image row at a time: derivatives, magnitude, angle, then the two orientation bins each
  // pixel's magnitude is split between and its share in each.
  std::vector<float> dx_, dy_, magnitude_, angle_;
  std::vector<int> low_bin_, high_bin_;
  std::vector<float> low_weight_, high_weight_;
  int left_neighbour_ = 0;   // the column read as x = -1 (border rule)
  int right_neighbour_ = 0;  // the column read after the last one used
  // The row's contribution to each block column, per cell column and bin, with one spare block
  // before and after so that pixels of the first and last cell need no test.
  std::vector<float> row_sums_;
};

}  // namespace ugvwatch::vision
