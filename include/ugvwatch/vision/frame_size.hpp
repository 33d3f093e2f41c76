// The rule for a camera whose frames are not of the size its calibration is for
// (docs/cameras.md, "Frame size and calibration"): the same size is used as it is; an exact
// integer binning or decimation of it (the same factor on both axes, e.g. 4096x4096 -> 2048x2048)
// is used with the intrinsics scaled by that factor; any other size is refused with a sentence
// saying why. A camera may deliver another size than configured: Aravis clamps the region to the
// sensor, V4L2 drivers pick their nearest mode, a recording may come from another setup.
#pragma once

#include <opencv2/core/types.hpp>
#include <optional>
#include <string>

#include "ugvwatch/vision/camera_geometry.hpp"

namespace ugvwatch::vision {

// frame size = calibration size * numerator / denominator; one of the two is 1.
struct FrameScale {
  int numerator = 1;
  int denominator = 1;
  [[nodiscard]] bool identity() const { return numerator == denominator; }
  [[nodiscard]] double factor() const { return static_cast<double>(numerator) / denominator; }
  friend bool operator==(const FrameScale&, const FrameScale&) = default;
};

struct FrameSizeVerdict {
  std::optional<FrameScale> scale;  // set: the frame can be used, with the intrinsics so scaled
  std::string reason;               // refused: "frame 2048x2048, calibration is for 4000x3000 ..."
  [[nodiscard]] bool accepted() const { return scale.has_value(); }
};

[[nodiscard]] FrameSizeVerdict judge_frame_size(cv::Size calibration, cv::Size frame);

// The calibration for frames `scale` times the size it was made for: fx, fy multiplied by the
// factor, the principal point moved with the pixel centres (OpenCV puts pixel i's centre at i,
// so c' = (c + 0.5) * s - 0.5). Distortion and extrinsics are in normalised or metric units and
// stay.
[[nodiscard]] CameraGeometry scale_calibration(const CameraGeometry& calibration,
                                                            FrameScale scale);

}  // namespace ugvwatch::vision
