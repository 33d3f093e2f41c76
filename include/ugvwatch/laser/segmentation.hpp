// Jump-distance segmentation of a scan into clusters (Fotiadis et al. 2013, section 4.1):
// mixed-pixel removal, split at jumps larger than T_delta, merge clusters closer than T_delta,
// drop clusters with too few points.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "ugvwatch/laser/cluster.hpp"
#include "ugvwatch/laser/points.hpp"
#include "ugvwatch/scan.hpp"

namespace ugvwatch::laser {

// Where the vehicle's own body is in the scan: readings within this bearing interval (REP-103,
// radians, min < max) and nearer than max_range_m are the robot, not the world, and are dropped
// before segmentation (docs/configuration.md, segmentation.vehicle_mask).
struct MaskRegion {
  double min_bearing_rad = 0.0;
  double max_bearing_rad = 0.0;
  double max_range_m = 0.0;
  [[nodiscard]] bool contains(double bearing_rad, double range_m) const {
    return range_m < max_range_m && bearing_rad >= min_bearing_rad && bearing_rad <= max_bearing_rad;
  }
  friend bool operator==(const MaskRegion&, const MaskRegion&) = default;
};

struct SegmentationParams {
  // T_delta: consecutive valid points farther apart than this start a new cluster. The paper's value.
  double jump_distance_m = 0.30;
  // Clusters whose closest points are nearer than this are merged (the paper uses T_delta again);
  // 0 disables merging.
  double merge_distance_m = 0.30;
  // Readings farther than this are treated like invalid ones (the UTM-30LX-EW's rated range).
  double max_range_m = 30.0;
  // Clusters with fewer points are noise (the paper: "less than three points").
  std::size_t min_points = 3;

  // Mixed pixels: a point whose range lies strictly between its two neighbours' ranges and whose
  // distance to each neighbour exceeds spacing_factor * rho * |dphi| + noise_m (rho its range,
  // dphi the bearing difference to that neighbour) is a reading that fell between two surfaces.
  bool remove_mixed_pixels = true;
  double mixed_pixel_spacing_factor = 5.0;  // tolerates surfaces up to ~78 deg of incidence
  double mixed_pixel_noise_m = 0.05;        // a little above the UTM-30LX-EW's +-30 mm accuracy

  // How many following segments each segment is compared with for merging; 0 compares all pairs.
  // Close segments are close in bearing too, so a bounded look-ahead loses little and bounds the
  // cost on noisy scans with hundreds of segments.
  std::size_t merge_lookahead = 16;

  // The vehicle's own body: readings in any of these regions are dropped first.
  std::vector<MaskRegion> vehicle_mask;
};

// Throws std::invalid_argument naming the first parameter out of range.
void validate(const SegmentationParams& params);

class Segmenter {
 public:
  explicit Segmenter(SegmentationParams params = {});

  [[nodiscard]] std::vector<Cluster> segment(const Scan& scan);
  // Same, reusing the storage of the clusters already in `out`: after the first scan of a size
  // (and of an `out` vector), no allocation.
  void segment(const Scan& scan, std::vector<Cluster>& out);

  [[nodiscard]] const SegmentationParams& params() const { return params_; }
  // Scan indices the mixed-pixel filter removed in the last call, ascending.
  [[nodiscard]] std::span<const std::size_t> removed_mixed_pixels() const { return removed_; }

 private:
  struct Segment {
    std::size_t begin = 0;  // into points_
    std::size_t end = 0;
    double min_x = 0.0, max_x = 0.0, min_y = 0.0, max_y = 0.0;
  };

  void remove_mixed_pixels();
  void split_at_jumps();
  void merge_close_segments();
  [[nodiscard]] bool segments_closer_than_threshold(const Segment& a, const Segment& b) const;
  [[nodiscard]] std::size_t find_root(std::size_t s);
  void build_clusters(std::vector<Cluster>& out);

  SegmentationParams params_;
  ScanProjector projector_;
  std::vector<ScanPoint> all_points_;
  std::vector<ScanPoint> points_;
  std::vector<std::size_t> removed_;
  std::vector<Segment> segments_;
  std::vector<std::size_t> parent_;
  std::vector<std::size_t> group_size_;
  std::vector<std::ptrdiff_t> group_slot_;
  std::vector<Cluster> spare_clusters_;  // storage of clusters a scan had fewer of
  std::size_t prepared_beams_ = 0;       // the scan size the storage was made for
};

}  // namespace ugvwatch::laser
