#include "ugvwatch/calibration/laser_overlay.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace ugvwatch::calibration {

cv::Mat draw_laser_points(const cv::Mat& image, std::span<const Eigen::Vector2d> laser_points,
                          const Extrinsics& extrinsics, const Intrinsics& intrinsics) {
  cv::Mat out;
  if (image.channels() == 1) {
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  } else {
    out = image.clone();
  }
  std::vector<cv::Point3d> in_front;
  for (const auto& p : laser_points) {
    const Eigen::Vector3d c =
        extrinsics.rotation * Eigen::Vector3d(p.x(), p.y(), 0.0) + extrinsics.translation;
    if (c.z() > 1e-3) in_front.emplace_back(c.x(), c.y(), c.z());
  }
  if (in_front.empty()) return out;
  std::vector<cv::Point2d> pixels;
  cv::projectPoints(in_front, cv::Vec3d(), cv::Vec3d(), intrinsics.camera_matrix(), intrinsics.distortion(),
                    pixels);
  for (const auto& px : pixels) cv::circle(out, px, 2, cv::Scalar(0, 0, 255), cv::FILLED, cv::LINE_AA);
  return out;
}

}  // namespace ugvwatch::calibration
