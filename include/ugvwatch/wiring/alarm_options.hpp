// The configuration's [alarm] section as the UDP sender's options.
#pragma once

#include "ugvwatch/config/config.hpp"
#include "ugvwatch/output/udp_sender.hpp"

namespace ugvwatch::wiring {

[[nodiscard]] output::UdpSenderOptions sender_options(const config::AlarmSettings& alarm);

}  // namespace ugvwatch::wiring
