// Which laser readings lie on the board: the documented rule is a window in bearing and range,
// chosen per view by the user (the board is the only object inside it).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "ugvwatch/scan.hpp"

namespace ugvwatch::calibration {

struct ScanWindow {
  double bearing_min_deg = 0.0;  // REP-103: 0 straight ahead, positive to the left
  double bearing_max_deg = 0.0;
  double range_min_m = 0.0;
  double range_max_m = std::numeric_limits<double>::infinity();
};

// Throws CalibrationError naming the bound that is out of order or not finite.
void validate(const ScanWindow& window);

// The valid readings (Scan::valid_reading) with bearing and range inside the window (both ends
// included), as laser-frame points, appended to `out`.
void select_points(const Scan& scan, const ScanWindow& window, std::vector<Eigen::Vector2d>& out);

// The UTM-30LX-EW's geometry for scans that carry none (a `ugvwatch scip-dump` line): step
// `front_step` straight ahead, `steps_per_turn` steps per revolution, readings 23..60000 mm.
[[nodiscard]] ScanGeometry scip_dump_geometry(int first_step, int front_step = 540,
                                              int steps_per_turn = 1440);

}  // namespace ugvwatch::calibration
