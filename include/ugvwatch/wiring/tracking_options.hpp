// The configuration's [tracking] section as the tracker's parameters (its `enabled` switch is the
// caller's business).
#pragma once

#include "ugvwatch/config/config.hpp"
#include "ugvwatch/tracking/tracker_params.hpp"

namespace ugvwatch::wiring {

[[nodiscard]] tracking::TrackerParams tracker_params(const config::TrackingSettings& settings);

}  // namespace ugvwatch::wiring
