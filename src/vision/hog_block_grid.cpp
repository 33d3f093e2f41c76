#include "ugvwatch/vision/hog_block_grid.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <stdexcept>

#include "ugvwatch/vision/hog_classifier.hpp"

namespace ugvwatch::vision {
namespace {

constexpr int cell_row_values = 2 * hog_bins;  // the two cells of one block row (or column)
constexpr float l2hys_clip = 0.2f;             // cv::HOGDescriptor's L2HysThreshold

// The weight with which a pixel at offset p (0..15) along one axis of a block adds to the block's
// first and second cell along that axis: the Gaussian of the block (sigma = 16 / 4 = 4, centred on
// 8 as OpenCV has it) times the linear interpolation between the cell centres (4 and 12). The
// outer quarter of each side falls to one cell only, with the weight it would have if the cell
// beyond the block were there. A pixel's weight in a block is the product of its two axes'.
struct AxisWeights {
  std::array<float, hog_block_px> first{};
  std::array<float, hog_block_px> second{};
};

AxisWeights make_axis_weights() {
  AxisWeights w;
  const float sigma = 0.25f * (hog_block_px + hog_block_px) / 2.0f;
  const float gauss_scale = 1.0f / (2.0f * sigma * sigma);
  for (int p = 0; p < hog_block_px; ++p) {
    const float d = static_cast<float>(p) - 0.5f * hog_block_px;
    const float gauss = std::exp(-d * d * gauss_scale);
    const float position = (static_cast<float>(p) + 0.5f) / hog_cell_px - 0.5f;  // in cells
    const int lower = static_cast<int>(std::floor(position));
    const float fraction = position - static_cast<float>(lower);
    if (lower < 0) {
      w.first[p] = gauss * fraction;
    } else if (lower == 0) {
      w.first[p] = gauss * (1.0f - fraction);
      w.second[p] = gauss * fraction;
    } else {
      w.second[p] = gauss * (1.0f - fraction);
    }
  }
  return w;
}

const AxisWeights axis_weights = make_axis_weights();

// L2-Hys as cv::HOGDescriptor does it: L2 with its regularisation (0.1 per value), clipped at
// 0.2, normalised again. Eigen's sums of squares run in several lanes; a plain loop would wait on
// each addition in turn.
void normalise_block(float* values) {
  Eigen::Map<Eigen::Matrix<float, hog_block_values, 1>> h(values);
  const float scale = 1.0f / (std::sqrt(h.squaredNorm()) + 0.1f * hog_block_values);
  h = (h * scale).cwiseMin(l2hys_clip);
  h *= 1.0f / (std::sqrt(h.squaredNorm()) + 1e-3f);
}

template <typename T>
void grow(std::vector<T>& v, std::size_t n) {
  if (v.size() < n) v.resize(n);
}

}  // namespace

void HogBlockGrid::compute(const cv::Mat& image) {
  if (image.type() != CV_8UC1) throw std::invalid_argument("HOG blocks need an 8-bit one-channel image");
  blocks_x_ = image.cols < hog_block_px ? 0 : (image.cols - hog_block_px) / hog_cell_px + 1;
  blocks_y_ = image.rows < hog_block_px ? 0 : (image.rows - hog_block_px) / hog_cell_px + 1;
  if (blocks_x_ == 0 || blocks_y_ == 0) {
    blocks_x_ = blocks_y_ = 0;
    return;
  }
  // Only the pixels the blocks cover: a remainder past the last block is read as a neighbour.
  const int width = (blocks_x_ + 1) * hog_cell_px;
  const int height = (blocks_y_ + 1) * hog_cell_px;
  const std::size_t block_count = static_cast<std::size_t>(blocks_x_) * blocks_y_;
  grow(blocks_, block_count * hog_block_values);
  std::fill_n(blocks_.begin(), block_count * hog_block_values, 0.0f);
  for (auto* row : {&dx_, &dy_, &magnitude_, &angle_, &low_weight_, &high_weight_}) grow(*row, std::size_t(width));
  grow(low_bin_, std::size_t(width));
  grow(high_bin_, std::size_t(width));
  grow(row_sums_, static_cast<std::size_t>(blocks_x_ + 2) * cell_row_values);

  cv::Size whole;
  cv::Point offset;
  image.locateROI(whole, offset);
  // The columns read beside the first and the last: beyond a view, the image it is a view of.
  left_neighbour_ = cv::borderInterpolate(offset.x - 1, whole.width, cv::BORDER_REFLECT_101) - offset.x;
  right_neighbour_ = cv::borderInterpolate(offset.x + width, whole.width, cv::BORDER_REFLECT_101) - offset.x;

  // A row outside the view is still inside the image it is a view of, or mirrored into it.
  const auto row_at = [&](int y) {
    const int mapped = cv::borderInterpolate(y + offset.y, whole.height, cv::BORDER_REFLECT_101) - offset.y;
    return image.data + static_cast<std::ptrdiff_t>(image.step[0]) * mapped;
  };
  for (int y = 0; y < height; ++y) {
    gradient_row(image.ptr(y), row_at(y - 1), row_at(y + 1), width);
    orientation_row(width);
    spread_row(y);
  }
  for (std::size_t b = 0; b < block_count; ++b) normalise_block(blocks_.data() + b * hog_block_values);
}

void HogBlockGrid::gradient_row(const unsigned char* row, const unsigned char* above, const unsigned char* below,
                                int width) {
  // Local pointers: stores through a member vector's data would make the compiler reload it.
  float* dx = dx_.data();
  float* dy = dy_.data();
  dx[0] = static_cast<float>(row[1]) - static_cast<float>(row[left_neighbour_]);
  for (int x = 1; x + 1 < width; ++x) dx[x] = static_cast<float>(row[x + 1]) - static_cast<float>(row[x - 1]);
  dx[width - 1] = static_cast<float>(row[right_neighbour_]) - static_cast<float>(row[width - 2]);
  for (int x = 0; x < width; ++x) dy[x] = static_cast<float>(below[x]) - static_cast<float>(above[x]);
  // The same magnitude and atan approximation as cv::cartToPolar, which cv::HOGDescriptor uses.
  cv::hal::magnitude32f(dx, dy, magnitude_.data(), width);
  cv::hal::fastAtan32f(dy, dx, angle_.data(), width, false);
}

void HogBlockGrid::orientation_row(int width) {
  // Unsigned orientation: 9 bins over 180 degrees, the magnitude split between the two bins whose
  // centres the angle lies between, as cv::HOGDescriptor::computeGradient does. Written without
  // branches (the angle covers 360 degrees, so half the pixels wrap) and without cvFloor's
  // intrinsic, so that the loop vectorises.
  const auto angle_scale = static_cast<float>(hog_bins / std::numbers::pi);
  const float* const angle = angle_.data();
  const float* const magnitude = magnitude_.data();
  int* const low_bin = low_bin_.data();
  int* const high_bin = high_bin_.data();
  float* const low = low_weight_.data();
  float* const high = high_weight_.data();
  for (int x = 0; x < width; ++x) {
    float a = angle[x] * angle_scale - 0.5f;
    int bin = static_cast<int>(a);
    bin -= static_cast<int>(static_cast<float>(bin) > a);  // floor
    a -= static_cast<float>(bin);
    bin += hog_bins * (static_cast<int>(bin < 0) - static_cast<int>(bin >= hog_bins));
    low_bin[x] = bin;
    high_bin[x] = bin + 1 - hog_bins * static_cast<int>(bin == hog_bins - 1);
    low[x] = magnitude[x] * (1.0f - a);
    high[x] = magnitude[x] * a;
  }
}

namespace {

struct Orientation {
  int low_bin;
  int high_bin;
  float low;
  float high;
};

}  // namespace

void HogBlockGrid::spread_row(int y) {
  // Along the row: into each block column the pixel lies in (the one starting at its cell and the
  // one starting a cell before), per cell column of that block. Spare blocks at both ends take the
  // contributions to blocks that do not exist.
  const std::size_t sums_size = static_cast<std::size_t>(blocks_x_ + 2) * cell_row_values;
  std::fill_n(row_sums_.begin(), sums_size, 0.0f);
  float* const sums = row_sums_.data() + cell_row_values;  // block column 0
  const int* const low_bin = low_bin_.data();
  const int* const high_bin = high_bin_.data();
  const float* const low = low_weight_.data();
  const float* const high = high_weight_.data();
  const auto& w = axis_weights;
  for (int cell = 0; cell <= blocks_x_; ++cell) {
    float* const here = sums + cell * cell_row_values;  // the block starting at this cell
    float* const before = here - cell_row_values;       // the block starting a cell before
    const int x0 = cell * hog_cell_px;
    // The cell's first half: only the first cell of the block starting here, both cells of the
    // block before (whose second half it is).
    for (int u = 0; u < hog_cell_px / 2; ++u) {
      const int x = x0 + u;
      const Orientation o{low_bin[x], high_bin[x], low[x], high[x]};
      const float here_first = w.first[std::size_t(u)];
      const float before_first = w.first[std::size_t(u + hog_cell_px)];
      const float before_second = w.second[std::size_t(u + hog_cell_px)];
      here[o.low_bin] += here_first * o.low;
      here[o.high_bin] += here_first * o.high;
      before[o.low_bin] += before_first * o.low;
      before[o.high_bin] += before_first * o.high;
      before[hog_bins + o.low_bin] += before_second * o.low;
      before[hog_bins + o.high_bin] += before_second * o.high;
    }
    // The second half: both cells of the block starting here, only the second cell (its outer
    // quarter) of the block before.
    for (int u = hog_cell_px / 2; u < hog_cell_px; ++u) {
      const int x = x0 + u;
      const Orientation o{low_bin[x], high_bin[x], low[x], high[x]};
      const float here_first = w.first[std::size_t(u)];
      const float here_second = w.second[std::size_t(u)];
      const float before_second = w.second[std::size_t(u + hog_cell_px)];
      here[o.low_bin] += here_first * o.low;
      here[o.high_bin] += here_first * o.high;
      here[hog_bins + o.low_bin] += here_second * o.low;
      here[hog_bins + o.high_bin] += here_second * o.high;
      before[hog_bins + o.low_bin] += before_second * o.low;
      before[hog_bins + o.high_bin] += before_second * o.high;
    }
  }
  // Down the column: the row's sums into the block rows it lies in, per cell row of the block.
  using CellRow = Eigen::Matrix<float, cell_row_values, 1>;
  const int cell_row = y / hog_cell_px;
  for (const int block_row : {cell_row, cell_row - 1}) {
    if (block_row < 0 || block_row >= blocks_y_) continue;
    const auto i = static_cast<std::size_t>(y - block_row * hog_cell_px);
    for (int cell_y = 0; cell_y < 2; ++cell_y) {
      const float weight = cell_y == 0 ? w.first[i] : w.second[i];
      if (weight == 0.0f) continue;
      float* target = blocks_.data() + static_cast<std::size_t>(block_row) * blocks_x_ * hog_block_values +
                      static_cast<std::size_t>(cell_y) * cell_row_values;
      const float* source = sums;
      for (int bx = 0; bx < blocks_x_; ++bx) {
        Eigen::Map<CellRow>(target) += weight * Eigen::Map<const CellRow>(source);
        target += hog_block_values;
        source += cell_row_values;
      }
    }
  }
}

}  // namespace ugvwatch::vision
