// From the configuration to what `ugvwatch view` draws (docs/view.md).
#pragma once

#include "ugvwatch/config/config.hpp"
#include "ugvwatch/view/cycle_message.hpp"

namespace ugvwatch::wiring {

// The configured alarm zone (alarm.zone_*), as the page outlines it.
[[nodiscard]] view::ZoneOutline view_zone(const config::Config& config);

}  // namespace ugvwatch::wiring
