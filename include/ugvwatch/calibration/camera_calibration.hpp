// Camera intrinsics and distortion from checkerboard images (Zhang's method as OpenCV implements
// it: corners, sub-pixel refinement, calibrateCamera with deviations and per-view errors).
#pragma once

#include <filesystem>
#include <opencv2/core/types.hpp>
#include <span>
#include <vector>

#include "ugvwatch/calibration/checkerboard.hpp"
#include "ugvwatch/calibration/intrinsics.hpp"

namespace ugvwatch::calibration {

struct CameraCalibrationOptions {
  std::size_t min_boards = 3;  // fewer images with the board found: an error
  bool fix_k3 = false;         // k3 = 0 (a wide-angle term that a few views only overfit)
};

struct ImageError {
  std::filesystem::path image;
  double rms_px = 0.0;  // this image's RMS reprojection error
};

struct CameraCalibration {
  Intrinsics intrinsics;
  Intrinsics standard_deviations;  // of each parameter, same units
  cv::Size image_size;
  double rms_px = 0.0;                // over every corner of every used image
  std::vector<ImageError> per_image;  // the images with the board, in input order
  std::vector<std::filesystem::path> board_not_found;
};

// Throws CalibrationError naming the file for an unreadable image or one whose size differs from
// the first image's, and when there are no images or fewer than `min_boards` with the board found
// (listing the images without it).
[[nodiscard]] CameraCalibration calibrate_camera(std::span<const std::filesystem::path> images,
                                                 const Checkerboard& board,
                                                 const CameraCalibrationOptions& options = {});

// The same from corners already found: `corners[i]` of `images[i]`. Exposed for callers that
// detect corners themselves; `board_not_found` is left empty.
[[nodiscard]] CameraCalibration calibrate_from_corners(std::span<const std::filesystem::path> images,
                                                       std::span<const std::vector<cv::Point2f>> corners,
                                                       const Checkerboard& board, cv::Size image_size,
                                                       const CameraCalibrationOptions& options = {});

}  // namespace ugvwatch::calibration
