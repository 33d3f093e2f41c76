#include "ugvwatch/vision/frame_size.hpp"

#include <string>

namespace ugvwatch::vision {
namespace {

// The integer n with big = small * n on both axes, if there is one.
std::optional<int> integer_factor(cv::Size big, cv::Size small) {
  if (small.width <= 0 || small.height <= 0) return std::nullopt;
  if (big.width % small.width != 0 || big.height % small.height != 0) return std::nullopt;
  const int n = big.width / small.width;
  if (n < 1 || big.height / small.height != n) return std::nullopt;
  return n;
}

}  // namespace

FrameSizeVerdict judge_frame_size(cv::Size calibration, cv::Size frame) {
  FrameSizeVerdict verdict;
  if (frame == calibration) {
    verdict.scale = FrameScale{};
  } else if (const auto binned = integer_factor(calibration, frame)) {
    verdict.scale = FrameScale{1, *binned};
  } else if (const auto enlarged = integer_factor(frame, calibration)) {
    verdict.scale = FrameScale{*enlarged, 1};
  } else {
    const auto size = [](cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); };
    verdict.reason = "frame " + size(frame) + ", calibration is for " + size(calibration) +
                     " (neither that size nor an integer binning of it)";
  }
  return verdict;
}

CameraGeometry scale_calibration(const CameraGeometry& calibration, FrameScale scale) {
  CameraGeometry out = calibration;
  const double s = scale.factor();
  out.fx = calibration.fx * s;
  out.fy = calibration.fy * s;
  out.cx = (calibration.cx + 0.5) * s - 0.5;
  out.cy = (calibration.cy + 0.5) * s - 0.5;
  return out;
}

}  // namespace ugvwatch::vision
