#include "ugvwatch/calibration/scan_selection.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "ugvwatch/calibration/error.hpp"
#include "ugvwatch/laser/points.hpp"

namespace ugvwatch::calibration {

void validate(const ScanWindow& w) {
  if (!std::isfinite(w.bearing_min_deg) || !std::isfinite(w.bearing_max_deg) ||
      w.bearing_min_deg > w.bearing_max_deg || w.bearing_min_deg < -180.0 || w.bearing_max_deg > 180.0)
    throw CalibrationError(
        fmt::format("select.bearing_deg [{}, {}]: needs finite bounds, min <= max, within [-180, 180]",
                    w.bearing_min_deg, w.bearing_max_deg));
  if (std::isnan(w.range_min_m) || std::isnan(w.range_max_m) || w.range_min_m < 0.0 ||
      w.range_min_m > w.range_max_m)
    throw CalibrationError(
        fmt::format("select.range_m [{}, {}]: needs 0 <= min <= max", w.range_min_m, w.range_max_m));
}

void select_points(const Scan& scan, const ScanWindow& window, std::vector<Eigen::Vector2d>& out) {
  validate(window);
  std::vector<laser::ScanPoint> points;
  try {
    points = laser::scan_points(scan);
  } catch (const std::invalid_argument& e) {
    throw CalibrationError(e.what());
  }
  constexpr double deg = std::numbers::pi / 180.0;
  for (const auto& p : points) {
    // Bearings compared in degrees, where the window was written, so that a bound on a step's
    // exact bearing (e.g. 10.25) selects that step despite rounding.
    const double bearing_deg = std::remainder(p.bearing_rad, 2.0 * std::numbers::pi) / deg;
    if (bearing_deg < window.bearing_min_deg - 1e-9 || bearing_deg > window.bearing_max_deg + 1e-9) continue;
    if (p.range_m < window.range_min_m || p.range_m > window.range_max_m) continue;
    out.emplace_back(p.point.x, p.point.y);
  }
}

ScanGeometry scip_dump_geometry(int first_step, int front_step, int steps_per_turn) {
  ScanGeometry g;
  g.first_step = first_step;
  g.cluster = 1;
  g.angle_increment_rad = 2.0 * std::numbers::pi / steps_per_turn;
  g.angle_of_step0_rad = -front_step * g.angle_increment_rad;
  g.min_range_mm = 23;
  g.max_range_mm = 60000;
  return g;
}

}  // namespace ugvwatch::calibration
