#include "ugvwatch/tracking/tracker_params.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ugvwatch::tracking {

namespace {

void require_positive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string("tracker: ") + name + " must be finite and > 0, got " +
                                std::to_string(value));
  }
}

void require_at_least_one(int value, const char* name) {
  if (value < 1) {
    throw std::invalid_argument(std::string("tracker: ") + name + " must be >= 1, got " +
                                std::to_string(value));
  }
}

}  // namespace

void validate(const TrackerParams& p) {
  require_positive(p.gate_distance_m, "gate_distance");
  require_at_least_one(p.confirm_hits, "confirm_hits");
  require_at_least_one(p.delete_misses, "delete_misses");
  require_positive(p.process_noise_mps2, "process_noise");
  require_positive(p.measurement_noise_m, "measurement_noise");
  require_positive(p.initial_speed_sigma_mps, "initial_speed_sigma");
  if (!(p.gate_probability > 0.0 && p.gate_probability < 1.0)) {
    throw std::invalid_argument("tracker: gate_probability must lie in (0, 1), got " +
                                std::to_string(p.gate_probability));
  }
}

double gate_threshold(const TrackerParams& p) {
  return -2.0 * std::log1p(-p.gate_probability);
}

}  // namespace ugvwatch::tracking
