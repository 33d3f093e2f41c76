// The configuration's [vision] section as the vision module's options.
#pragma once

#include "ugvwatch/config/config.hpp"
#include "ugvwatch/vision/vision_detector.hpp"

namespace ugvwatch::wiring {

// Throws std::invalid_argument naming the key the vision module cannot honour (a window other
// than 128 x 64, a stride not a multiple of 8, ...).
[[nodiscard]] vision::VisionOptions vision_options(const config::VisionSettings& settings);

}  // namespace ugvwatch::wiring
