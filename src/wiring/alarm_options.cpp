#include "ugvwatch/wiring/alarm_options.hpp"

namespace ugvwatch::wiring {

output::UdpSenderOptions sender_options(const config::AlarmSettings& alarm) {
  output::UdpSenderOptions options;
  options.destinations = alarm.destinations;
  options.multicast_ttl = alarm.multicast_ttl;
  options.multicast_interface = alarm.multicast_interface;
  return options;
}

}  // namespace ugvwatch::wiring
