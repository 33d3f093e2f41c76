#include "ugvwatch/evaluation/static_clutter.hpp"

#include <algorithm>
#include <cmath>

#include "ugvwatch/laser/points.hpp"

namespace ugvwatch::evaluation {

OccupancyMap::OccupancyMap(StaticClutterParams params) : params_(params) {}

std::int64_t OccupancyMap::key(std::int64_t ix, std::int64_t iy) const {
  return (ix << 32) ^ (iy & 0xffffffffLL);
}

void OccupancyMap::add(const Scan& scan) {
  for (std::size_t i = 0; i < scan.ranges_mm.size(); ++i) {
    if (!scan.valid_reading(i)) continue;
    const laser::Point2 p = laser::point_from_polar(static_cast<double>(scan.ranges_mm[i]) / 1000.0,
                                                    scan.geometry.bearing_rad(i));
    const auto ix = static_cast<std::int64_t>(std::floor(p.x / params_.cell_m));
    const auto iy = static_cast<std::int64_t>(std::floor(p.y / params_.cell_m));
    Cell& cell = cells_[key(ix, iy)];
    if (cell.last_scan == scans_) continue;
    cell.last_scan = scans_;
    ++cell.count;
  }
  ++scans_;
}

double OccupancyMap::occupancy(laser::Point2 p) const {
  if (scans_ == 0) return 0.0;
  const auto ix = static_cast<std::int64_t>(std::floor(p.x / params_.cell_m));
  const auto iy = static_cast<std::int64_t>(std::floor(p.y / params_.cell_m));
  std::uint32_t best = 0;
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      if (const auto it = cells_.find(key(ix + dx, iy + dy)); it != cells_.end())
        best = std::max(best, it->second.count);
  return static_cast<double>(best) / static_cast<double>(scans_);
}

bool OccupancyMap::is_static(const laser::Cluster& cluster) const {
  if (cluster.points.empty()) return false;
  const auto fixed = std::count_if(cluster.points.begin(), cluster.points.end(),
                                   [&](laser::Point2 p) { return occupancy(p) >= params_.min_occupancy; });
  return static_cast<double>(fixed) >= params_.min_static_points * static_cast<double>(cluster.points.size());
}

}  // namespace ugvwatch::evaluation
