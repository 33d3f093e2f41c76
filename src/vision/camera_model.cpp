#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ugvwatch/vision/projection.hpp"

namespace ugvwatch::vision {
namespace {

void require_finite(double value, const char* field) {
  if (!std::isfinite(value))
    throw std::invalid_argument(std::string("calibration.") + field + " is not finite");
}

}  // namespace

CameraModel::CameraModel(const CameraGeometry& c, cv::Size image_size)
    : fx_(c.fx),
      fy_(c.fy),
      cx_(c.cx),
      cy_(c.cy),
      k1_(c.k1),
      k2_(c.k2),
      k3_(c.k3),
      p1_(c.p1),
      p2_(c.p2),
      mount_height_(c.mount_height),
      image_size_(image_size) {
  const std::pair<double, const char*> scalars[] = {
      {c.fx, "fx"}, {c.fy, "fy"}, {c.cx, "cx"}, {c.cy, "cy"}, {c.k1, "k1"},
      {c.k2, "k2"}, {c.k3, "k3"}, {c.p1, "p1"}, {c.p2, "p2"}, {c.mount_height, "mount_height"}};
  for (const auto& [value, name] : scalars) require_finite(value, name);
  if (c.fx <= 0.0) throw std::invalid_argument("calibration.fx must be > 0");
  if (c.fy <= 0.0) throw std::invalid_argument("calibration.fy must be > 0");
  if (image_size.width <= 0 || image_size.height <= 0)
    throw std::invalid_argument("camera image size must be positive");
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      require_finite(c.rotation[3 * r + k], "rotation");
      rotation_(r, k) = c.rotation[3 * r + k];
    }
    require_finite(c.translation[r], "translation");
    translation_(r) = c.translation[r];
  }
  // A projection through a non-rotation would shear the scene silently; refuse it.
  const double orthonormality =
      (rotation_.transpose() * rotation_ - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthonormality > 1e-6 || rotation_.determinant() <= 0.0)
    throw std::invalid_argument("calibration.rotation is not a rotation (orthonormal, determinant +1)");
}

Eigen::Vector3d CameraModel::to_camera(const Eigen::Vector3d& laser_point) const {
  return rotation_ * laser_point + translation_;
}

std::optional<cv::Point2d> CameraModel::project_camera_point(const Eigen::Vector3d& p) const {
  if (!(p.z() > min_depth_m)) return std::nullopt;
  const double x = p.x() / p.z();
  const double y = p.y() / p.z();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1_ + r2 * (k2_ + r2 * k3_));
  const double xd = x * radial + 2.0 * p1_ * x * y + p2_ * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1_ * (r2 + 2.0 * y * y) + 2.0 * p2_ * x * y;
  return cv::Point2d(fx_ * xd + cx_, fy_ * yd + cy_);
}

std::optional<cv::Point2d> CameraModel::project(const Eigen::Vector3d& laser_point) const {
  return project_camera_point(to_camera(laser_point));
}

bool CameraModel::inside_image(cv::Point2d pixel) const {
  return pixel.x >= 0.0 && pixel.y >= 0.0 && pixel.x < image_size_.width && pixel.y < image_size_.height;
}

}  // namespace ugvwatch::vision
