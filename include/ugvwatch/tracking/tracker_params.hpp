// What the tracker is tuned by: the five [tracking] settings of the configuration, plus two
// constants of the model that the configuration does not expose (docs/tracking.md).
#pragma once

namespace ugvwatch::tracking {

struct TrackerParams {
  double gate_distance_m = 1.0;       // farthest a detection may be from a track's prediction
  int confirm_hits = 3;               // consecutive hits that confirm a tentative track
  int delete_misses = 20;             // consecutive misses that delete a confirmed track
  double process_noise_mps2 = 2.0;    // standard deviation of the white acceleration
  double measurement_noise_m = 0.10;  // standard deviation of a detection's x and y
  // Not in the configuration:
  double gate_probability = 0.999;       // of the chi-square (2 dof) Mahalanobis gate
  double initial_speed_sigma_mps = 1.5;  // velocity uncertainty of a new track (walking people)
  friend bool operator==(const TrackerParams&, const TrackerParams&) = default;
};

// Throws std::invalid_argument naming the first parameter out of range: distances and noises must be
// finite and > 0, confirm_hits and delete_misses >= 1, gate_probability in (0, 1).
void validate(const TrackerParams& params);

// The squared Mahalanobis distance below which a detection passes the gate: the chi-square
// quantile for 2 degrees of freedom, -2 ln(1 - gate_probability) (13.8 for 0.999).
[[nodiscard]] double gate_threshold(const TrackerParams& params);

}  // namespace ugvwatch::tracking
