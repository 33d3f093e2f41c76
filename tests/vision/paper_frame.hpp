// The frame of the paper's camera (a Point Grey Firefly MV at 752 x 480) that the vision tests
// build their scenes in.
#pragma once

#include <numbers>
#include <opencv2/core/types.hpp>

namespace ugvwatch::testing {

inline const cv::Size kPaperFrameSize{752, 480};
inline constexpr double kDegree = std::numbers::pi / 180.0;

}  // namespace ugvwatch::testing
