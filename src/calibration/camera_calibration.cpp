#include "ugvwatch/calibration/camera_calibration.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "ugvwatch/calibration/error.hpp"

namespace ugvwatch::calibration {
namespace fs = std::filesystem;
namespace {

std::string size_text(cv::Size size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

std::string name_list(std::span<const fs::path> paths) {
  std::string text;
  for (const auto& p : paths) text += (text.empty() ? "" : ", ") + p.string();
  return text;
}

}  // namespace

CameraCalibration calibrate_camera(std::span<const fs::path> images, const Checkerboard& board,
                                   const CameraCalibrationOptions& options) {
  validate(board);
  if (images.empty()) throw CalibrationError("no images given");
  std::vector<fs::path> with_board;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<fs::path> not_found;
  cv::Size image_size;
  for (const auto& path : images) {
    const cv::Mat grey = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
    if (grey.empty()) throw CalibrationError(path.string() + ": cannot be read as an image");
    if (image_size.empty()) {
      image_size = grey.size();
    } else if (grey.size() != image_size) {
      throw CalibrationError(path.string() + ": image size " + size_text(grey.size()) + " differs from " +
                             size_text(image_size) + " of " + images.front().string() +
                             "; all images must come from one camera mode");
    }
    if (auto found = find_board_corners(grey, board)) {
      with_board.push_back(path);
      corners.push_back(std::move(*found));
    } else {
      not_found.push_back(path);
    }
  }
  if (with_board.size() < options.min_boards) {
    std::string message = "the " + size_text(board.inner_corners) + " board was found in " +
                          std::to_string(with_board.size()) + " of " + std::to_string(images.size()) +
                          " images; at least " + std::to_string(options.min_boards) + " are needed";
    if (!not_found.empty()) message += " (not found in: " + name_list(not_found) + ")";
    throw CalibrationError(message);
  }
  auto result = calibrate_from_corners(with_board, corners, board, image_size, options);
  result.board_not_found = std::move(not_found);
  return result;
}

CameraCalibration calibrate_from_corners(std::span<const fs::path> images,
                                         std::span<const std::vector<cv::Point2f>> corners,
                                         const Checkerboard& board, cv::Size image_size,
                                         const CameraCalibrationOptions& options) {
  validate(board);
  if (images.size() != corners.size())
    throw CalibrationError("calibrate_from_corners: " + std::to_string(images.size()) + " images but " +
                           std::to_string(corners.size()) + " corner sets");
  if (images.size() < options.min_boards)
    throw CalibrationError(std::to_string(images.size()) + " views with the board; at least " +
                           std::to_string(options.min_boards) + " are needed");
  const auto expected = static_cast<std::size_t>(board.inner_corners.area());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (corners[i].size() != expected)
      throw CalibrationError(images[i].string() + ": " + std::to_string(corners[i].size()) +
                             " corners, the board has " + std::to_string(expected));
  }
  const std::vector<std::vector<cv::Point3f>> object(images.size(), board.object_points());
  const std::vector<std::vector<cv::Point2f>> image_points(corners.begin(), corners.end());

  cv::Mat camera_matrix, distortion, std_intrinsics, std_extrinsics, per_view;
  std::vector<cv::Mat> rvecs, tvecs;
  const int flags = options.fix_k3 ? cv::CALIB_FIX_K3 : 0;
  double rms = 0.0;
  try {
    rms = cv::calibrateCamera(  // the overload with deviations and per-view errors
        object, image_points, image_size, camera_matrix, distortion, rvecs, tvecs, std_intrinsics,
        std_extrinsics, per_view, flags,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, DBL_EPSILON));
  } catch (const cv::Exception& e) {
    throw CalibrationError(std::string("calibration failed: ") + e.what());
  }

  const auto k = [&](int r, int c) { return camera_matrix.at<double>(r, c); };
  const auto d = [&](int i) {
    return i < static_cast<int>(distortion.total()) ? distortion.at<double>(i) : 0.0;
  };
  const auto s = [&](int i) { return std_intrinsics.at<double>(i); };
  CameraCalibration result;
  result.intrinsics = Intrinsics{k(0, 0), k(1, 1), k(0, 2), k(1, 2), d(0), d(1), d(2), d(3), d(4)};
  // OpenCV's order of the deviations: fx fy cx cy k1 k2 p1 p2 k3 ...
  result.standard_deviations = Intrinsics{s(0), s(1), s(2), s(3), s(4), s(5), s(6), s(7), s(8)};
  result.image_size = image_size;
  result.rms_px = rms;
  for (std::size_t i = 0; i < images.size(); ++i)
    result.per_image.push_back({images[i], per_view.at<double>(static_cast<int>(i))});
  return result;
}

}  // namespace ugvwatch::calibration
