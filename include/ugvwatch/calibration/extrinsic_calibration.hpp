// Laser-to-camera extrinsics from views of a planar board seen by both sensors (Zhang and Pless,
// "Extrinsic calibration of a camera and laser range finder", IROS 2004). In each view the camera
// gives the board plane n . x = d (camera frame) and the laser gives points p on the board (laser
// frame, scan plane z = 0); the extrinsics p_camera = R p + T make every such point satisfy
// n . (R p + T) = d. A linear estimate (needs 5 views) or a set of starting rotations is refined by
// Levenberg-Marquardt on the point-to-plane distances, the rotation as a rotation vector.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ugvwatch/calibration/board_plane.hpp"

namespace ugvwatch::calibration {

struct PlaneView {
  std::string name;                           // for messages ("view 3", the image file)
  Plane plane;                                // camera frame
  std::vector<Eigen::Vector2d> laser_points;  // laser frame (REP-103, x forward, y left), metres
};

// p_camera = rotation * p_laser + translation; the convention of config::CalibrationSettings.
struct Extrinsics {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // m
};

struct ExtrinsicOptions {
  // Also refined from, beside the linear estimate and the 24 axis-aligned rotations (e.g. the
  // extrinsics of the current configuration).
  std::optional<Extrinsics> initial_guess;
  int max_iterations = 200;
  std::size_t min_points_per_view = 3;
  // RMS angle of the board normals out of their best-fitting common plane. When every normal lies
  // in one plane (parallel boards included) the translation along that plane's normal is
  // unobservable: below `min_normal_spread_deg` an error, below `warn_normal_spread_deg` a warning.
  double min_normal_spread_deg = 1.0;
  double warn_normal_spread_deg = 5.0;
  std::size_t recommended_views = 5;  // fewer: a warning (no linear estimate, local minima possible)
};

struct ViewResidual {
  std::string name;
  std::size_t points = 0;
  double rms_mm = 0.0;   // point-to-plane distance
  double mean_mm = 0.0;  // signed: a board plane (or laser range) bias shows up here
};

struct ExtrinsicCalibration {
  Extrinsics extrinsics;
  Eigen::Vector3d rotation_vector = Eigen::Vector3d::Zero();  // axis * angle (rad) of `rotation`
  std::optional<Extrinsics> linear_estimate;                  // when 5 or more views allow it
  std::string start;  // the starting point the solution was refined from: "linear", "initial guess",
                      // "axis-aligned rotation"
  int iterations = 0;
  double rms_mm = 0.0;
  std::vector<ViewResidual> views;
  double normal_spread_deg = 0.0;
  // 1-sigma uncertainty from the residuals and the Jacobian: rotation about the camera axes (deg),
  // translation (mm, camera frame).
  Eigen::Vector3d rotation_sigma_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d translation_sigma_mm = Eigen::Vector3d::Zero();
  double condition_number = 0.0;  // of the scale-normalised normal matrix J^T J
  std::vector<std::string> warnings;
};

// Throws CalibrationError when fewer than 3 views are given, a view has fewer than
// `min_points_per_view` points (naming it), the board normals are (nearly) coplanar or parallel,
// or no solution puts the laser points in front of the camera.
[[nodiscard]] ExtrinsicCalibration calibrate_extrinsic(std::span<const PlaneView> views,
                                                       const ExtrinsicOptions& options = {});

// Zhang and Pless's linear solution: H = [r1 r2 T] from n^T H (x, y, 1)^T = d by least squares,
// then the nearest rotation to [r1 r2 r1 x r2]. nullopt when the views do not determine H (fewer
// than 5 views in general position).
[[nodiscard]] std::optional<Extrinsics> linear_extrinsic_estimate(std::span<const PlaneView> views);

// Signed point-to-plane distance (m) of a laser point under `extrinsics`.
[[nodiscard]] double plane_residual(const Extrinsics& extrinsics, const Plane& plane,
                                    const Eigen::Vector2d& laser_point);

}  // namespace ugvwatch::calibration
