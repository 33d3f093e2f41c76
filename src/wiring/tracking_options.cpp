#include "ugvwatch/wiring/tracking_options.hpp"

namespace ugvwatch::wiring {

tracking::TrackerParams tracker_params(const config::TrackingSettings& settings) {
  tracking::TrackerParams p;
  p.gate_distance_m = settings.gate_distance;
  p.confirm_hits = settings.confirm_hits;
  p.delete_misses = settings.delete_misses;
  p.process_noise_mps2 = settings.process_noise;
  p.measurement_noise_m = settings.measurement_noise;
  return p;
}

}  // namespace ugvwatch::wiring
