// Which Hokuyo the simulated sensor presents: its PP reply (steps, resolution, ranges, motor speed)
// and the model names of VV and II. The UTM-30LX-EW by default; any other geometry a SCIP 2.0
// scanner reports can be presented too (a 1024-step scanner with AMIN 128, AMAX 895, say), so that
// the driver's handling of PP is tested against more than one sensor (docs/simulator.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ugvwatch/hokuyo/sensor_info.hpp"

namespace ugvwatch::sim {

using InfoFields = std::vector<std::pair<std::string, std::string>>;

// MODL UTM-30LX-EW, DMIN 23, DMAX 60000, ARES 1440, AMIN 0, AMAX 1080, AFRT 540, SCAN 2400.
[[nodiscard]] hokuyo::SensorParameters utm30lx_ew_parameters();

// The scanner of the real development recordings (docs/evaluation.md, "Real scans"): 1024 steps a
// turn (0.35 deg), AMIN 128, AMAX 895 (768 beams over 270 deg), AFRT 512, 450 rpm (7.5 Hz) unless
// `rpm` says otherwise; the UTM-30LX-EW's ranges.
[[nodiscard]] hokuyo::SensorParameters steps_1024_parameters(int rpm = 450);

// Throws std::invalid_argument naming the field that no sensor could report (AMIN > AMAX, ...).
void validate(const hokuyo::SensorParameters& sensor);

[[nodiscard]] InfoFields parameter_fields(const hokuyo::SensorParameters& sensor);  // PP
[[nodiscard]] InfoFields version_fields(const hokuyo::SensorParameters& sensor);    // VV
// Steps the sensor reports values for: indexes 0..last_step of a full scan buffer.
[[nodiscard]] inline std::size_t step_count(const hokuyo::SensorParameters& sensor) {
  return static_cast<std::size_t>(sensor.last_step) + 1;
}
[[nodiscard]] inline std::int64_t scan_period_ns(const hokuyo::SensorParameters& sensor) {
  return sensor.geometry(0).scan_period_ns;
}

// The sensor that measured scans of `geometry` with `beams` values at `scans_per_second`: ARES from
// the angle increment, the front step half a turn on (AFRT = ARES / 2, so bearing 0 is straight
// ahead), AMIN and AMAX where the first and last beam lie. Empty when no whole-step sensor fits
// (an increment that is not 2 pi / n, or a first beam between two steps).
[[nodiscard]] std::optional<hokuyo::SensorParameters> parameters_for_scans(const ScanGeometry& geometry,
                                                                           std::size_t beams,
                                                                           double scans_per_second,
                                                                           std::string model);

}  // namespace ugvwatch::sim
