// Test scenes: a scan ray-cast against circles (legs, poles) and line segments (walls), with the
// geometry of a real scanner. Each beam remembers which shape it hit, so tests know the truth.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "ugvwatch/scan.hpp"

namespace ugvwatch::laser::testing {

inline constexpr double kDeg = std::numbers::pi / 180.0;
inline constexpr std::uint32_t kNoEcho = 1;  // a SCIP error code (< 23)

// UTM-30LX-EW: 1440 steps per turn, steps 0..1080, step 0 at -135 degrees.
inline ScanGeometry utm_geometry() {
  ScanGeometry g;
  g.first_step = 0;
  g.angle_increment_rad = 2.0 * std::numbers::pi / 1440.0;
  g.angle_of_step0_rad = -540.0 * g.angle_increment_rad;
  g.min_range_mm = 23;
  g.max_range_mm = 30000;
  g.scan_period_ns = 25'000'000;
  return g;
}

// The resolution of the paper's recordings: 1024 steps per turn (0.3516 degrees), 768 readings.
inline ScanGeometry coarse_geometry() {
  ScanGeometry g = utm_geometry();
  g.angle_increment_rad = 2.0 * std::numbers::pi / 1024.0;
  g.angle_of_step0_rad = -384.0 * g.angle_increment_rad;
  return g;
}

inline constexpr std::size_t kUtmReadings = 1081;
inline constexpr std::size_t kCoarseReadings = 769;

struct Circle {
  double cx, cy, r;
};
struct Wall {
  double ax, ay, bx, by;
};

class Scene {
 public:
  int add(Circle c) {
    circles_.push_back({c, next_id_});
    return next_id_++;
  }
  int add(Wall w) {
    walls_.push_back({w, next_id_});
    return next_id_++;
  }

  struct Result {
    Scan scan;
    std::vector<int> hit;  // shape id per beam, -1 for no echo
  };

  [[nodiscard]] Result cast(const ScanGeometry& geometry = utm_geometry(),
                            std::size_t n = kUtmReadings) const {
    Result out;
    out.scan.geometry = geometry;
    out.scan.ranges_mm.resize(n);
    out.hit.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
      const double phi = geometry.bearing_rad(i);
      const double dx = std::cos(phi);
      const double dy = std::sin(phi);
      double best = std::numeric_limits<double>::infinity();
      int id = -1;
      for (const auto& [c, cid] : circles_) {
        // |t d - c|^2 = r^2  ->  t^2 - 2 t (d.c) + |c|^2 - r^2 = 0
        const double dc = dx * c.cx + dy * c.cy;
        const double disc = dc * dc - (c.cx * c.cx + c.cy * c.cy - c.r * c.r);
        if (disc < 0.0) continue;
        const double t = dc - std::sqrt(disc);
        if (t > 0.0 && t < best) best = t, id = cid;
      }
      for (const auto& [w, wid] : walls_) {
        // t d = a + u (b - a), u in [0, 1]
        const double ex = w.bx - w.ax, ey = w.by - w.ay;
        const double den = dx * ey - dy * ex;
        if (std::abs(den) < 1e-12) continue;
        const double t = (w.ax * ey - w.ay * ex) / den;
        const double u = (w.ax * dy - w.ay * dx) / den;
        if (t > 0.0 && u >= 0.0 && u <= 1.0 && t < best) best = t, id = wid;
      }
      if (id >= 0 && best * 1000.0 <= geometry.max_range_mm) {
        out.scan.ranges_mm[i] = static_cast<std::uint32_t>(std::lround(best * 1000.0));
        out.hit[i] = id;
      } else {
        out.scan.ranges_mm[i] = kNoEcho;
      }
    }
    return out;
  }

 private:
  std::vector<std::pair<Circle, int>> circles_;
  std::vector<std::pair<Wall, int>> walls_;
  int next_id_ = 0;
};

// Beams that hit shape `id`.
inline std::vector<std::size_t> beams_hitting(const std::vector<int>& hit, int id) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < hit.size(); ++i) {
    if (hit[i] == id) out.push_back(i);
  }
  return out;
}

// A person seen at upper-leg height: two legs of radius 0.06 m whose surfaces are `gap_m` apart,
// centred at distance `range_m` and bearing `bearing_rad`.
inline std::pair<int, int> add_person(Scene& scene, double range_m, double bearing_rad, double gap_m) {
  const double half = 0.06 + gap_m / 2.0;
  const double cx = range_m * std::cos(bearing_rad), cy = range_m * std::sin(bearing_rad);
  const double px = -std::sin(bearing_rad), py = std::cos(bearing_rad);  // across the line of sight
  const int a = scene.add(Circle{cx - half * px, cy - half * py, 0.06});
  const int b = scene.add(Circle{cx + half * px, cy + half * py, 0.06});
  return {a, b};
}

}  // namespace ugvwatch::laser::testing
