#include "ugvwatch/wiring/view_options.hpp"

namespace ugvwatch::wiring {

view::ZoneOutline view_zone(const config::Config& config) {
  const auto& z = config.alarm.zone;
  return {z.x_min, z.x_max, z.y_min, z.y_max};
}

}  // namespace ugvwatch::wiring
