// From the configuration to what `ugvwatch view` draws (docs/view.md).
#pragma once

#include "ugvwatch/config/config.hpp"
#include "ugvwatch/view/cycle_message.hpp"
#include "ugvwatch/view/debug_stream.hpp"

namespace ugvwatch::wiring {

// The configured alarm zone (alarm.zone_*), as the page outlines it.
[[nodiscard]] view::ZoneOutline view_zone(const config::Config& config);

// The daemon's debug stream ([view]); view.stream must be set (and valid: the loader checked it).
[[nodiscard]] view::DebugStreamOptions debug_stream_options(const config::Config& config);

}  // namespace ugvwatch::wiring
