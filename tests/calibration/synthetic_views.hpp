// Synthetic calibration data with a known truth: checkerboard images rendered through a known
// camera (cv::projectPoints, anti-aliased polygons, blur, noise) and the laser readings a
// UTM-30LX-EW mounted with known extrinsics would return from the same board.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "ugvwatch/calibration/checkerboard.hpp"
#include "ugvwatch/calibration/extrinsic_calibration.hpp"
#include "ugvwatch/calibration/intrinsics.hpp"

namespace ugvwatch::calibration::testing {

struct CameraTruth {
  Intrinsics intrinsics;
  cv::Size image_size;
};

// Board frame -> camera frame: x_camera = R(rvec) x_board + tvec.
struct BoardPose {
  cv::Vec3d rvec;
  cv::Vec3d tvec;
};

// The board's centre at `centre` (camera frame, m), its plane first aligned with the image plane,
// then turned about the camera's x axis, y axis and its own normal (degrees).
BoardPose board_pose(const Checkerboard& board, const Eigen::Vector3d& centre, double tilt_x_deg,
                     double tilt_y_deg, double spin_deg);

// Half a square of white margin around the outer squares, the printed sheet's border.
struct PanelExtent {
  double x_min, x_max, y_min, y_max;  // board frame, m
};
PanelExtent panel_extent(const Checkerboard& board);

// Whether the whole panel projects inside the image, `margin_px` from its border.
bool panel_inside_image(const CameraTruth& camera, const Checkerboard& board, const BoardPose& pose,
                        double margin_px);

// Board poses for an intrinsic calibration: near and far, across the image, tilted both ways;
// only those whose panel lies wholly inside the image.
std::vector<BoardPose> camera_calibration_poses(const CameraTruth& camera, const Checkerboard& board);

struct RenderOptions {
  int supersampling = 4;
  double blur_sigma_px = 0.6;
  double noise_sigma = 2.0;  // grey levels
  std::uint64_t seed = 1;
};

// A grey image (CV_8U) of the board on a mid-grey background.
cv::Mat render_board(const CameraTruth& camera, const Checkerboard& board, const BoardPose& pose,
                     const RenderOptions& options = {});

Plane true_plane(const BoardPose& pose);

// UTM-30LX-EW steps 0..1080 (0.25 deg, step 540 ahead): which hit the panel, and where.
struct LaserHit {
  std::size_t step = 0;
  double range_m = 0.0;  // noisy
};
std::vector<LaserHit> laser_hits_on_panel(const Extrinsics& laser_to_camera, const Checkerboard& board,
                                          const BoardPose& pose, double range_sigma_m, std::mt19937_64& rng);

Eigen::Vector2d laser_point(const LaserHit& hit);
double step_bearing_rad(std::size_t step);

// A full 1081-step scan: the board hits, a wall at `wall_m` elsewhere (range in mm as sent).
std::vector<std::uint32_t> scan_with_board(const std::vector<LaserHit>& hits, double wall_m);

// A laser-camera view set: the board 1.8-3 m ahead across the camera's field of view, crossed by
// the scan plane, tilted about both axes; only views whose panel lies inside the image and that the
// laser hits `min_hits` times.
struct ExtrinsicScene {
  CameraTruth camera;
  Checkerboard board;
  Extrinsics laser_to_camera;
  std::vector<BoardPose> poses;
};
ExtrinsicScene extrinsic_scene(std::size_t min_hits = 20);

// Nominal mounting turned by small angles: the camera below, behind and beside the laser.
Extrinsics mounting(double yaw_deg, double pitch_deg, double roll_deg,
                    const Eigen::Vector3d& camera_in_laser);

}  // namespace ugvwatch::calibration::testing
