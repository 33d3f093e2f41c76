#include "ugvwatch/wiring/view_options.hpp"

namespace ugvwatch::wiring {

view::ZoneOutline view_zone(const config::Config& config) {
  const auto& z = config.alarm.zone;
  return {z.x_min, z.x_max, z.y_min, z.y_max};
}

view::DebugStreamOptions debug_stream_options(const config::Config& config) {
  view::DebugStreamOptions o;
  o.destination = config::parse_udp_destination(config.view.stream).value();
  o.image_hz = config.view.image_hz;
  o.image.max_width = config.view.image_width;
  o.zone = view_zone(config);
  return o;
}

}  // namespace ugvwatch::wiring
