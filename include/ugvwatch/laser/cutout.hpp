// Fixed-size, depth-normalised windows of the range profile around a point of a scan: the input of
// the cutout network (DROW, Beyer et al. 2017; DR-SPAAM, Jia et al. 2020; docs/laser.md, "The
// cutout network"). A window covers a fixed width in metres at the centre's range, whatever the
// scanner's angular resolution, so one network serves the UTM-30LX-EW's 0.25 deg and other
// scanners' 0.35 deg alike.
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "ugvwatch/scan.hpp"

namespace ugvwatch::laser {

struct CutoutParams {
  double width_m = 1.0;     // across the line of sight, at the centre's range
  double depth_m = 0.5;     // ranges are clipped to centre +- depth_m, then scaled to [-1, 1]
  std::size_t points = 48;  // samples across the width

  // Empty when usable, else what is wrong (names the field).
  [[nodiscard]] std::string problem() const;
  friend bool operator==(const CutoutParams&, const CutoutParams&) = default;
};

// Fills `out` (params.points values) with the window centred on bearing `bearing_rad` at range
// `range_m`: sample k looks along the bearing of the k-th of `points` equal steps across the width
// and takes the nearest reading's range r, giving clamp(r - range_m, -depth, depth) / depth.
// Readings that are invalid (no return, error code) or outside the scan count as far behind the
// centre (+1): a gap looks like open space, as the network saw it in training.
void make_cutout(const Scan& scan, double bearing_rad, double range_m, const CutoutParams& params,
                 std::span<float> out);

}  // namespace ugvwatch::laser
