// The planar checkerboard target: its inner-corner grid, its metric layout, and finding it in an
// image with sub-pixel corners.
#pragma once

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <optional>
#include <string_view>
#include <vector>

namespace ugvwatch::calibration {

struct Checkerboard {
  cv::Size inner_corners;  // columns x rows of inner corners (squares - 1 in each direction)
  double square_m = 0.0;   // side of one square, metres

  // Board-frame coordinates (z = 0) of the inner corners, row by row, in the order
  // cv::findChessboardCorners reports them.
  [[nodiscard]] std::vector<cv::Point3f> object_points() const;
};

// "9x6" -> 9 columns x 6 rows of inner corners. Throws CalibrationError naming the text unless
// both are integers in [3, 100] (OpenCV's detector needs at least 3 in each direction).
[[nodiscard]] cv::Size parse_inner_corners(std::string_view text);

// Throws CalibrationError unless the grid is valid (see parse_inner_corners) and the square side
// lies in (0, 10] m.
void validate(const Checkerboard& board);

// The inner corners of `board` in a grey image, refined to sub-pixel accuracy; nullopt when the
// whole grid is not found.
[[nodiscard]] std::optional<std::vector<cv::Point2f>> find_board_corners(const cv::Mat& grey,
                                                                         const Checkerboard& board);

}  // namespace ugvwatch::calibration
