#include "ugvwatch/laser/cutout.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ugvwatch::laser {

std::string CutoutParams::problem() const {
  if (!(std::isfinite(width_m) && width_m > 0.0)) return "cutout width_m must be finite and > 0";
  if (!(std::isfinite(depth_m) && depth_m > 0.0)) return "cutout depth_m must be finite and > 0";
  if (points < 4 || points > 1024) return "cutout points must be within 4..1024";
  return {};
}

void make_cutout(const Scan& scan, double bearing_rad, double range_m, const CutoutParams& params,
                 std::span<float> out) {
  if (out.size() != params.points) throw std::invalid_argument("make_cutout: out must hold params.points values");
  const ScanGeometry& g = scan.geometry;
  const double per_value = g.angle_increment_rad * g.cluster;
  const double centre = std::max(range_m, 0.05);
  const double half_angle = std::atan2(0.5 * params.width_m, centre);
  const double step = 2.0 * half_angle / static_cast<double>(params.points);
  // The index of the value whose bearing is phi, from ScanGeometry::bearing_rad solved for it.
  const double index_of_zero = (-g.angle_of_step0_rad / g.angle_increment_rad - g.first_step -
                                (g.cluster - 1) / 2.0) / g.cluster;
  const auto count = static_cast<long>(scan.ranges_mm.size());
  for (std::size_t k = 0; k < params.points; ++k) {
    const double phi = bearing_rad - half_angle + (static_cast<double>(k) + 0.5) * step;
    const long i = std::lround(index_of_zero + phi / per_value);
    float v = 1.0F;
    if (i >= 0 && i < count && scan.valid_reading(static_cast<std::size_t>(i))) {
      const double r = scan.ranges_mm[static_cast<std::size_t>(i)] / 1000.0;
      v = static_cast<float>(std::clamp((r - centre) / params.depth_m, -1.0, 1.0));
    }
    out[k] = v;
  }
}

}  // namespace ugvwatch::laser
