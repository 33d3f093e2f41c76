#include "ugvwatch/calibration/board_plane.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>

namespace ugvwatch::calibration {

Plane plane_from_board_pose(const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  cv::Matx33d rotation;
  cv::Rodrigues(rvec, rotation);
  // The board's z axis in the camera frame is its normal; every board point, its origin included,
  // is at the same distance along it.
  Plane plane;
  plane.normal = Eigen::Vector3d(rotation(0, 2), rotation(1, 2), rotation(2, 2)).normalized();
  plane.distance = plane.normal.dot(Eigen::Vector3d(tvec[0], tvec[1], tvec[2]));
  if (plane.distance < 0.0) {
    plane.normal = -plane.normal;
    plane.distance = -plane.distance;
  }
  return plane;
}

std::optional<BoardObservation> observe_board(const cv::Mat& grey, const Checkerboard& board,
                                              const Intrinsics& intrinsics) {
  const auto corners = find_board_corners(grey, board);
  if (!corners) return std::nullopt;
  const auto object = board.object_points();
  const cv::Mat camera_matrix(intrinsics.camera_matrix());
  const cv::Mat distortion = intrinsics.distortion();
  cv::Vec3d rvec, tvec;
  // The iterative (Levenberg-Marquardt) solver minimises the reprojection error, the maximum
  // likelihood pose under pixel noise; its own initialisation handles a planar target.
  cv::solvePnP(object, *corners, camera_matrix, distortion, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
  std::vector<cv::Point2f> reprojected;
  cv::projectPoints(object, rvec, tvec, camera_matrix, distortion, reprojected);
  double sum = 0.0;
  for (std::size_t i = 0; i < reprojected.size(); ++i) {
    const cv::Point2f e = reprojected[i] - (*corners)[i];
    sum += static_cast<double>(e.dot(e));
  }
  BoardObservation observation;
  observation.plane = plane_from_board_pose(rvec, tvec);
  observation.corners = corners->size();
  observation.reprojection_rms_px = std::sqrt(sum / static_cast<double>(reprojected.size()));
  return observation;
}

}  // namespace ugvwatch::calibration
