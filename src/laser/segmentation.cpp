#include "ugvwatch/laser/segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "kept_storage.hpp"

namespace ugvwatch::laser {
namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("segmentation parameter ") + what);
}

// Squared distance from p to the axis-aligned box, 0 inside it.
double squared_distance_to_box(Point2 p, double min_x, double max_x, double min_y, double max_y) {
  const double dx = std::max({0.0, min_x - p.x, p.x - max_x});
  const double dy = std::max({0.0, min_y - p.y, p.y - max_y});
  return dx * dx + dy * dy;
}

}  // namespace

void validate(const SegmentationParams& p) {
  require(std::isfinite(p.jump_distance_m) && p.jump_distance_m > 0.0,
          "jump_distance_m must be finite and > 0");
  require(std::isfinite(p.merge_distance_m) && p.merge_distance_m >= 0.0,
          "merge_distance_m must be finite and >= 0");
  require(std::isfinite(p.max_range_m) && p.max_range_m > 0.0, "max_range_m must be finite and > 0");
  require(p.min_points >= 1, "min_points must be >= 1");
  require(std::isfinite(p.mixed_pixel_spacing_factor) && p.mixed_pixel_spacing_factor >= 0.0,
          "mixed_pixel_spacing_factor must be finite and >= 0");
  require(std::isfinite(p.mixed_pixel_noise_m) && p.mixed_pixel_noise_m >= 0.0,
          "mixed_pixel_noise_m must be finite and >= 0");
  for (const auto& m : p.vehicle_mask) {
    require(std::isfinite(m.min_bearing_rad) && std::isfinite(m.max_bearing_rad) && m.min_bearing_rad < m.max_bearing_rad,
            "vehicle_mask: each region needs finite bearings, min < max");
    require(std::isfinite(m.max_range_m) && m.max_range_m > 0.0, "vehicle_mask: max_range_m must be finite and > 0");
  }
}

Segmenter::Segmenter(SegmentationParams params) : params_(params) {
  validate(params_);
}

std::vector<Cluster> Segmenter::segment(const Scan& scan) {
  std::vector<Cluster> out;
  segment(scan, out);
  return out;
}

void Segmenter::segment(const Scan& scan, std::vector<Cluster>& out) {
  const auto beams = scan.ranges_mm.size();
  if (beams > prepared_beams_ || out.capacity() < max_clusters(beams, params_.min_points)) {
    prepared_beams_ = std::max(prepared_beams_, beams);
    prepare_storage(out, spare_clusters_, max_clusters(prepared_beams_, params_.min_points), [&](Cluster& c) {
      c.indices.reserve(prepared_beams_);
      c.points.reserve(prepared_beams_);
    });
    points_.reserve(prepared_beams_);
  }
  projector_.project(scan, all_points_);
  std::erase_if(all_points_, [&](const ScanPoint& p) {
    if (p.range_m > params_.max_range_m) return true;
    return std::any_of(params_.vehicle_mask.begin(), params_.vehicle_mask.end(),
                       [&](const MaskRegion& m) { return m.contains(p.bearing_rad, p.range_m); });
  });
  remove_mixed_pixels();
  split_at_jumps();
  merge_close_segments();
  build_clusters(out);
}

void Segmenter::remove_mixed_pixels() {
  removed_.clear();
  points_.clear();
  const std::size_t n = all_points_.size();
  for (std::size_t k = 0; k < n; ++k) {
    const ScanPoint& p = all_points_[k];
    bool mixed = false;
    if (params_.remove_mixed_pixels && k > 0 && k + 1 < n) {
      const ScanPoint& prev = all_points_[k - 1];
      const ScanPoint& next = all_points_[k + 1];
      const double lo = std::min(prev.range_m, next.range_m);
      const double hi = std::max(prev.range_m, next.range_m);
      if (lo < p.range_m && p.range_m < hi) {
        // The spacing a surface facing the beam would show at this range and bearing step; the
        // factor allows for oblique surfaces, the constant for range noise.
        const auto limit = [&](const ScanPoint& q) {
          return params_.mixed_pixel_spacing_factor * p.range_m * std::abs(p.bearing_rad - q.bearing_rad) +
                 params_.mixed_pixel_noise_m;
        };
        mixed = distance(p.point, prev.point) > limit(prev) && distance(p.point, next.point) > limit(next);
      }
    }
    if (mixed) {
      removed_.push_back(p.index);
    } else {
      points_.push_back(p);
    }
  }
}

void Segmenter::split_at_jumps() {
  segments_.clear();
  const double t2 = params_.jump_distance_m * params_.jump_distance_m;
  for (std::size_t k = 0; k < points_.size(); ++k) {
    const Point2 p = points_[k].point;
    if (k == 0 || squared_distance(points_[k - 1].point, p) > t2) {
      segments_.push_back({k, k, p.x, p.x, p.y, p.y});
    }
    Segment& s = segments_.back();
    s.end = k + 1;
    s.min_x = std::min(s.min_x, p.x);
    s.max_x = std::max(s.max_x, p.x);
    s.min_y = std::min(s.min_y, p.y);
    s.max_y = std::max(s.max_y, p.y);
  }
}

bool Segmenter::segments_closer_than_threshold(const Segment& a, const Segment& b) const {
  const double t2 = params_.merge_distance_m * params_.merge_distance_m;
  // a precedes b in bearing, so the closest pair is usually a's tail and b's head: search there first.
  for (std::size_t i = a.end; i-- > a.begin;) {
    const Point2 pa = points_[i].point;
    if (squared_distance_to_box(pa, b.min_x, b.max_x, b.min_y, b.max_y) >= t2) continue;
    for (std::size_t j = b.begin; j < b.end; ++j) {
      if (squared_distance(pa, points_[j].point) < t2) return true;
    }
  }
  return false;
}

std::size_t Segmenter::find_root(std::size_t s) {
  while (parent_[s] != s) {
    parent_[s] = parent_[parent_[s]];
    s = parent_[s];
  }
  return s;
}

void Segmenter::merge_close_segments() {
  const std::size_t count = segments_.size();
  parent_.resize(count);
  std::iota(parent_.begin(), parent_.end(), std::size_t{0});
  const double t2 = params_.merge_distance_m * params_.merge_distance_m;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t last =
        params_.merge_lookahead == 0 ? count : std::min(count, i + 1 + params_.merge_lookahead);
    for (std::size_t j = i + 1; j < last; ++j) {
      const Segment& a = segments_[i];
      const Segment& b = segments_[j];
      const double dx = std::max({0.0, b.min_x - a.max_x, a.min_x - b.max_x});
      const double dy = std::max({0.0, b.min_y - a.max_y, a.min_y - b.max_y});
      if (dx * dx + dy * dy >= t2) continue;
      const std::size_t ra = find_root(i);
      const std::size_t rb = find_root(j);
      if (ra == rb) continue;
      if (segments_closer_than_threshold(a, b)) parent_[std::max(ra, rb)] = std::min(ra, rb);
    }
  }
}

void Segmenter::build_clusters(std::vector<Cluster>& out) {
  const std::size_t count = segments_.size();
  group_size_.assign(count, 0);
  group_slot_.assign(count, -1);
  for (std::size_t s = 0; s < count; ++s) group_size_[find_root(s)] += segments_[s].end - segments_[s].begin;

  // Clusters come out in the order of their first reading.
  std::size_t clusters = 0;
  for (std::size_t s = 0; s < count; ++s) {
    const std::size_t root = find_root(s);
    if (group_slot_[root] < 0 && group_size_[root] >= params_.min_points) {
      group_slot_[root] = static_cast<std::ptrdiff_t>(clusters++);
    }
  }
  resize_keeping_storage(out, clusters, spare_clusters_);
  for (Cluster& c : out) {
    c.indices.clear();
    c.points.clear();
  }
  for (std::size_t s = 0; s < count; ++s) {
    const std::ptrdiff_t slot = group_slot_[find_root(s)];
    if (slot < 0) continue;
    Cluster& c = out[static_cast<std::size_t>(slot)];
    for (std::size_t k = segments_[s].begin; k < segments_[s].end; ++k) {
      c.indices.push_back(points_[k].index);
      c.points.push_back(points_[k].point);
    }
  }
  for (Cluster& c : out) update_summary(c);
}

}  // namespace ugvwatch::laser
