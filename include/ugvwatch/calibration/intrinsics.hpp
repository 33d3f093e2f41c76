// The camera's intrinsics as the configuration holds them (OpenCV's pinhole model, distortion
// k1 k2 p1 p2 k3) and their OpenCV matrix form.
#pragma once

#include <opencv2/core/mat.hpp>

#include "ugvwatch/config/config.hpp"

namespace ugvwatch::calibration {

struct Intrinsics {
  double fx = 0.0;  // px
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  double k1 = 0.0;
  double k2 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;
  double k3 = 0.0;

  [[nodiscard]] static Intrinsics from_settings(const config::CalibrationSettings& settings);
  // `settings` with the intrinsic keys replaced (the extrinsics and mount height are kept).
  [[nodiscard]] config::CalibrationSettings applied_to(config::CalibrationSettings settings) const;

  [[nodiscard]] cv::Matx33d camera_matrix() const;
  // 1x5, OpenCV's order: k1 k2 p1 p2 k3.
  [[nodiscard]] cv::Mat distortion() const;

  friend bool operator==(const Intrinsics&, const Intrinsics&) = default;
};

}  // namespace ugvwatch::calibration
