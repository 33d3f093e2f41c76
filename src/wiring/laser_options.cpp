#include "ugvwatch/wiring/laser_options.hpp"

namespace ugvwatch::wiring {

laser::SegmentationParams segmentation_params(const config::SegmentationSettings& s) {
  laser::SegmentationParams p;
  p.jump_distance_m = s.jump_distance;
  p.merge_distance_m = s.merge_distance;
  p.merge_lookahead = static_cast<std::size_t>(s.merge_lookahead);
  constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
  for (const auto& m : s.vehicle_mask) p.vehicle_mask.push_back({m[0] * kRadPerDeg, m[1] * kRadPerDeg, m[2]});
  p.min_points = static_cast<std::size_t>(s.min_points);
  p.max_range_m = s.max_range;
  p.remove_mixed_pixels = s.remove_mixed_pixels;
  p.mixed_pixel_spacing_factor = s.mixed_pixel_spacing_factor;
  p.mixed_pixel_noise_m = s.mixed_pixel_noise;
  return p;
}

laser::FeatureSet feature_set_of(config::LaserFeatureSet set) {
  switch (set) {
    case config::LaserFeatureSet::basis:
      return laser::FeatureSet::basis;
    case config::LaserFeatureSet::basis_dist:
      return laser::FeatureSet::basis_dist;
    case config::LaserFeatureSet::proposed:
      return laser::FeatureSet::proposed;
    case config::LaserFeatureSet::proposed_context:
      return laser::FeatureSet::proposed_context;
  }
  return laser::FeatureSet::proposed;
}

}  // namespace ugvwatch::wiring
