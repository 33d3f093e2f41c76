#include "ugvwatch/calibration/checkerboard.hpp"

#include <charconv>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "ugvwatch/calibration/error.hpp"

namespace ugvwatch::calibration {
namespace {

constexpr int min_corners = 3;
constexpr int max_corners = 100;

bool valid_count(int n) {
  return n >= min_corners && n <= max_corners;
}

std::optional<int> parse_int(std::string_view text) {
  int value = 0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

}  // namespace

std::vector<cv::Point3f> Checkerboard::object_points() const {
  std::vector<cv::Point3f> points;
  points.reserve(static_cast<std::size_t>(inner_corners.area()));
  for (int row = 0; row < inner_corners.height; ++row)
    for (int col = 0; col < inner_corners.width; ++col)
      points.emplace_back(static_cast<float>(col * square_m), static_cast<float>(row * square_m), 0.0f);
  return points;
}

cv::Size parse_inner_corners(std::string_view text) {
  const auto x = text.find_first_of("xX");
  const auto fail = [&] {
    return CalibrationError("board \"" + std::string(text) +
                            "\": expected COLSxROWS inner corners, each an integer in [3, 100] (e.g. 9x6)");
  };
  if (x == std::string_view::npos) throw fail();
  const auto cols = parse_int(text.substr(0, x));
  const auto rows = parse_int(text.substr(x + 1));
  if (!cols || !rows || !valid_count(*cols) || !valid_count(*rows)) throw fail();
  return {*cols, *rows};
}

void validate(const Checkerboard& board) {
  if (!valid_count(board.inner_corners.width) || !valid_count(board.inner_corners.height))
    throw CalibrationError("board: " + std::to_string(board.inner_corners.width) + "x" +
                           std::to_string(board.inner_corners.height) +
                           " inner corners; each must be in [3, 100]");
  if (!(board.square_m > 0.0 && board.square_m <= 10.0))
    throw CalibrationError("board square: " + std::to_string(board.square_m) + " m; must be in (0, 10]");
}

std::optional<std::vector<cv::Point2f>> find_board_corners(const cv::Mat& grey, const Checkerboard& board) {
  // The classic detector needs seconds (ten on a 752x480 image) to give up on an image that shows a
  // board of another size, as when --board is mistyped; the sector-based one decides in a tenth of
  // that, so it rules first on whether the board is there at all.
  std::vector<cv::Point2f> sector_corners;
  if (!cv::findChessboardCornersSB(grey, board.inner_corners, sector_corners, 0)) return std::nullopt;
  std::vector<cv::Point2f> corners;
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  // Where only the sector-based detector finds the grid, its corners (sub-pixel already, in the
  // same row-by-row order, possibly from the opposite corner: an equally valid board frame) serve.
  if (!cv::findChessboardCorners(grey, board.inner_corners, corners, flags)) return sector_corners;
  // The refinement window must stay inside one square: the detector's corners are a pixel or two
  // off, and a window reaching the next corner would pull towards it.
  double min_spacing = std::numeric_limits<double>::infinity();
  const int cols = board.inner_corners.width;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if ((static_cast<int>(i) + 1) % cols != 0)
      min_spacing = std::min(min_spacing, static_cast<double>(cv::norm(corners[i + 1] - corners[i])));
    if (i + static_cast<std::size_t>(cols) < corners.size())
      min_spacing = std::min(min_spacing, static_cast<double>(cv::norm(corners[i + cols] - corners[i])));
  }
  const int half_window = std::clamp(static_cast<int>(std::floor(min_spacing / 2.0)) - 1, 2, 11);
  cv::cornerSubPix(grey, corners, cv::Size(half_window, half_window), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  return corners;
}

}  // namespace ugvwatch::calibration
