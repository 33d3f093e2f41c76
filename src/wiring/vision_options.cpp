#include "ugvwatch/wiring/vision_options.hpp"

#include <stdexcept>

namespace ugvwatch::wiring {

vision::VisionOptions vision_options(const config::VisionSettings& s) {
  if (s.window_px[0] != vision::hog_window_size.height || s.window_px[1] != vision::hog_window_size.width)
    throw std::invalid_argument("vision.window_px: only [128, 64] is supported (the paper's HOG window)");
  vision::VisionOptions o;
  o.method = s.method;
  o.fixed_window = {s.fixed_roi[0], s.fixed_roi[1]};
  o.adaptive.region = {s.roi[0], s.roi[1]};
  o.adaptive.min_window = {s.min_window[0], s.min_window[1]};
  o.adaptive.stride_px = s.stride_px;
  o.adaptive.scale_factor = s.scale_factor;
  o.adaptive.probability_threshold = s.probability_threshold;
  o.limits.max_range_m = s.max_range;
  vision::validate(o.adaptive);
  if (!(o.fixed_window.height_m > 0.0 && o.fixed_window.width_m > 0.0))
    throw std::invalid_argument("vision.fixed_roi: both sizes must be positive");
  return o;
}

}  // namespace ugvwatch::wiring
