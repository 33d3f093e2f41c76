// Where a human raises the alarm (docs/alarms.md).
#pragma once

namespace ugvwatch::pipeline {

// Axis-aligned rectangle in the laser frame (REP-103), metres.
struct AlarmZone {
  double x_min = 0.0;
  double x_max = 10.0;
  double y_min = -5.0;
  double y_max = 5.0;
  [[nodiscard]] bool contains(double x, double y) const {
    return x >= x_min && x <= x_max && y >= y_min && y <= y_max;
  }
  friend bool operator==(const AlarmZone&, const AlarmZone&) = default;
};

}  // namespace ugvwatch::pipeline
