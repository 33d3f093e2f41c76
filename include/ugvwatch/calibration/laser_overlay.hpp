// A visual check of extrinsics: a view's laser points drawn where the calibration projects them
// into its image. They should lie across the board.
#pragma once

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <span>

#include "ugvwatch/calibration/extrinsic_calibration.hpp"
#include "ugvwatch/calibration/intrinsics.hpp"

namespace ugvwatch::calibration {

// A colour copy of `image` (grey or BGR) with each point in front of the camera marked.
[[nodiscard]] cv::Mat draw_laser_points(const cv::Mat& image, std::span<const Eigen::Vector2d> laser_points,
                                        const Extrinsics& extrinsics, const Intrinsics& intrinsics);

}  // namespace ugvwatch::calibration
