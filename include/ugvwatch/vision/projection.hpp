// Laser-to-image projection (Fotiadis et al. 2013, section 7.1): the extrinsics R, T take a point
// from the laser frame (REP-103: x forward, y left, z up; the scan plane is z = 0) into the camera's
// optical frame (x right, y down, z forward); the pinhole model with OpenCV's distortion
// (k1 k2 p1 p2 k3) takes it to pixels.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/types.hpp>
#include <optional>

#include "ugvwatch/vision/camera_geometry.hpp"
#include "ugvwatch/laser/cluster.hpp"

namespace ugvwatch::vision {

class CameraModel {
 public:
  // Points closer to the camera plane than this (camera z, metres) are treated as behind it: the
  // pinhole division is meaningless there.
  static constexpr double min_depth_m = 1e-3;

  // Throws std::invalid_argument naming the calibration field that cannot describe a camera
  // (non-finite value, focal length <= 0, rotation not orthonormal, image size <= 0).
  CameraModel(const CameraGeometry& calibration, cv::Size image_size);

  [[nodiscard]] Eigen::Vector3d to_camera(const Eigen::Vector3d& laser_point) const;
  // A camera-frame point with distortion applied; nullopt when it is not in front of the camera.
  [[nodiscard]] std::optional<cv::Point2d> project_camera_point(const Eigen::Vector3d& camera_point) const;
  [[nodiscard]] std::optional<cv::Point2d> project(const Eigen::Vector3d& laser_point) const;

  [[nodiscard]] bool inside_image(cv::Point2d pixel) const;
  [[nodiscard]] cv::Size image_size() const { return image_size_; }
  [[nodiscard]] double fx() const { return fx_; }
  [[nodiscard]] double fy() const { return fy_; }
  // Height of the scan plane above the ground; the ground is z = -mount_height in the laser frame.
  [[nodiscard]] double mount_height() const { return mount_height_; }

 private:
  Eigen::Matrix3d rotation_;
  Eigen::Vector3d translation_;
  double fx_, fy_, cx_, cy_;
  double k1_, k2_, k3_, p1_, p2_;
  double mount_height_;
  cv::Size image_size_;
};

enum class Visibility {
  seen,
  behind_camera,  // the centroid is not in front of the camera
  outside_image,  // the centroid's column or the whole person box lies outside the image
  too_far,        // farther than the usable range of the vision module
  cut_by_border,  // (ROI stage) too little of the region lies inside the image
};

[[nodiscard]] const char* to_string(Visibility visibility);

// A cluster as the camera sees it. Pixels are distorted image coordinates; `depth_m` is the
// centroid's camera z, the "distance" of the paper's Eq. 1 (the pinhole scale is f / z).
struct ClusterProjection {
  Visibility visibility = Visibility::behind_camera;
  cv::Point2d centroid;  // on the scan plane
  cv::Point2d first;     // the cluster's extremes on the scan plane (a behind-camera extreme is left at 0)
  cv::Point2d last;
  cv::Point2d ground;  // below the centroid, on the ground
  cv::Point2d top;     // above the centroid, at ground + object height
  double depth_m = 0.0;
  double range_m = 0.0;  // from the laser (the cluster's own range)
  [[nodiscard]] bool seen() const { return visibility == Visibility::seen; }
};

struct ProjectionLimits {
  double object_height_m = 1.75;  // the paper's medium human height (175 +- 15 cm)
  double max_range_m = 15.63;     // vision.max_range
};

[[nodiscard]] ClusterProjection project_cluster(const CameraModel& camera, const laser::Cluster& cluster,
                                                const ProjectionLimits& limits);

// The image row of the ground at a laser-frame horizontal position (the ground line of a level
// platform); nullopt when that ground point is behind the camera.
[[nodiscard]] std::optional<cv::Point2d> project_ground(const CameraModel& camera, double x_m, double y_m);

}  // namespace ugvwatch::vision
