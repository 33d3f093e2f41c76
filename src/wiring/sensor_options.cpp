#include "ugvwatch/wiring/sensor_options.hpp"

namespace ugvwatch::wiring {

hokuyo::HokuyoDriverOptions laser_driver_options(const config::Config& config) {
  const auto& laser = config.laser;
  hokuyo::HokuyoDriverOptions o;
  o.host = laser.address.endpoint.host;
  o.port = laser.address.endpoint.port;
  if (laser.address.transport == config::LaserTransport::serial) o.device = laser.address.device;
  o.baud = laser.baud;
  o.steps.first = laser.first_step;
  o.steps.last = laser.last_step;
  o.request.cluster = laser.cluster;
  o.request.skip_scans = laser.skip_scans;
  o.request.intensities = laser.intensities;
  o.connect_timeout = std::chrono::milliseconds(laser.connect_timeout_ms);
  o.stall_timeout = std::chrono::milliseconds(laser.stall_timeout_ms);
  o.backoff_min = std::chrono::milliseconds(laser.reconnect_backoff_min_ms);
  o.backoff_max = std::chrono::milliseconds(laser.reconnect_backoff_max_ms);
  o.reply_timeout = std::chrono::milliseconds(laser.reply_timeout_ms);
  o.stale_after = std::chrono::milliseconds(laser.stale_timeout_ms);
  return o;
}

}  // namespace ugvwatch::wiring
