// How the vision module sizes a cluster's region of interest in the image (docs/vision.md).
#pragma once

namespace ugvwatch::vision {

enum class RoiMethod {
  fixed,     // one window of vision.fixed_roi, scored once
  adaptive,  // a larger region searched with a pyramid of windows (the paper's Algorithm 2)
};

}  // namespace ugvwatch::vision
