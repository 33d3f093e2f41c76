// The checkerboard's plane in the camera frame, from its pose: the plane n . x = d (n unit, d > 0,
// metres, camera optical frame) that the laser points on the board must lie on.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <optional>

#include "ugvwatch/calibration/checkerboard.hpp"
#include "ugvwatch/calibration/intrinsics.hpp"

namespace ugvwatch::calibration {

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, pointing away from the camera
  double distance = 0.0;                              // of the plane from the camera centre, m, > 0
};

// A board pose from cv::solvePnP (rotation vector and translation of the board frame in the camera
// frame, metres): the board lies in its frame's z = 0 plane.
[[nodiscard]] Plane plane_from_board_pose(const cv::Vec3d& rvec, const cv::Vec3d& tvec);

struct BoardObservation {
  Plane plane;
  double reprojection_rms_px = 0.0;  // of the corners under the solved pose
  std::size_t corners = 0;
};

// Finds the board in a grey image and solves its pose with the known intrinsics; nullopt when the
// board is not found.
[[nodiscard]] std::optional<BoardObservation> observe_board(const cv::Mat& grey, const Checkerboard& board,
                                                            const Intrinsics& intrinsics);

}  // namespace ugvwatch::calibration
