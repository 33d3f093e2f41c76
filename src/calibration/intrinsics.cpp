#include "ugvwatch/calibration/intrinsics.hpp"

namespace ugvwatch::calibration {

Intrinsics Intrinsics::from_settings(const config::CalibrationSettings& s) {
  return Intrinsics{s.fx, s.fy, s.cx, s.cy, s.k1, s.k2, s.p1, s.p2, s.k3};
}

config::CalibrationSettings Intrinsics::applied_to(config::CalibrationSettings settings) const {
  settings.fx = fx;
  settings.fy = fy;
  settings.cx = cx;
  settings.cy = cy;
  settings.k1 = k1;
  settings.k2 = k2;
  settings.p1 = p1;
  settings.p2 = p2;
  settings.k3 = k3;
  return settings;
}

cv::Matx33d Intrinsics::camera_matrix() const {
  return {fx,  0.0, cx,  //
          0.0, fy,  cy,  //
          0.0, 0.0, 1.0};
}

cv::Mat Intrinsics::distortion() const {
  return (cv::Mat_<double>(1, 5) << k1, k2, p1, p2, k3);
}

}  // namespace ugvwatch::calibration
