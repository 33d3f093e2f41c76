// A person's body drawn at random within anthropometric ranges (docs/simulator.md). The evaluation
// scenes draw from ranges of their own, wider than the paper's scenarios, with the same draws in
// the same order, so that a seed gives the same person whichever ranges it is used with.
#pragma once

#include "ugvwatch/sim/person.hpp"
#include "ugvwatch/sim/random.hpp"

namespace ugvwatch::sim {

struct UniformRange {
  double lo = 0.0;
  double hi = 0.0;
};

struct BodyRanges {
  UniformRange height_m{1.60, 1.90};
  // Radii and the hip half width at a height of 1.75 m; they scale with the height.
  UniformRange thigh_radius_m{0.065, 0.085};
  UniformRange knee_radius_m{0.048, 0.060};
  UniformRange calf_radius_m{0.050, 0.060};
  UniformRange hip_half_width_m{0.08, 0.10};
  // Step length = 0.415 × height × this (step length about 0.41 of body height).
  UniformRange step_factor{0.92, 1.08};
  UniformRange stance_half_spread_m{0.10, 0.15};
  // A uniform draw below skirt_below gives a skirt, below coat_below a coat, else neither.
  double skirt_below = 0.15;
  UniformRange skirt_hem_m{0.45, 0.60};
  double coat_below = 0.25;
  UniformRange coat_hem_m{0.55, 0.70};
  double bag_probability = 0.2;
  double dark_clothing_probability = 0.2;
};

PersonBody random_body(Rng& rng, const BodyRanges& ranges = {});

}  // namespace ugvwatch::sim
