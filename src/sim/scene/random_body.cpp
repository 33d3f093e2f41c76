#include "ugvwatch/sim/random_body.hpp"

#include <algorithm>

#include "ugvwatch/sim/material.hpp"

namespace ugvwatch::sim {

namespace {

double draw(Rng& rng, UniformRange range) {
  return rng.uniform(range.lo, range.hi);
}

}  // namespace

PersonBody random_body(Rng& rng, const BodyRanges& ranges) {
  PersonBody b;
  b.height_m = draw(rng, ranges.height_m);
  const double scale = b.height_m / 1.75;
  b.thigh_radius_m = draw(rng, ranges.thigh_radius_m) * scale;
  b.knee_radius_m = draw(rng, ranges.knee_radius_m) * scale;
  b.calf_radius_m = draw(rng, ranges.calf_radius_m) * scale;
  b.hip_half_width_m = draw(rng, ranges.hip_half_width_m) * scale;
  b.step_length_m = 0.415 * b.height_m * draw(rng, ranges.step_factor);
  b.stance_half_spread_m = draw(rng, ranges.stance_half_spread_m);
  const double garment = rng.uniform();
  if (garment < ranges.skirt_below) {
    b.garment = Garment::skirt;
    b.hem_height_m = draw(rng, ranges.skirt_hem_m);
  } else if (garment < ranges.coat_below) {
    b.garment = Garment::coat;
    b.hem_height_m = draw(rng, ranges.coat_hem_m);
  }
  if (b.garment != Garment::none) b.hem_height_m = std::min(b.hem_height_m, b.crotch_height() - 0.05);
  b.carries_bag = rng.bernoulli(ranges.bag_probability);
  b.bag_side = rng.bernoulli(0.5) ? 1.0 : -1.0;
  b.clothing =
      rng.bernoulli(ranges.dark_clothing_probability) ? materials::dark_fabric() : materials::fabric();
  return b;
}

}  // namespace ugvwatch::sim
