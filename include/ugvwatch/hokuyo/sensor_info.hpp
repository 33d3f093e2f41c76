// What the sensor says about itself: VV (version), PP (parameters), II (state).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "ugvwatch/common/result.hpp"
#include "ugvwatch/hokuyo/scip_response.hpp"
#include "ugvwatch/scan.hpp"

namespace ugvwatch::hokuyo {

// The PP reply; every field is read from the sensor, none assumed.
struct SensorParameters {
  std::string model;               // MODL
  std::uint32_t min_range_mm = 0;  // DMIN
  std::uint32_t max_range_mm = 0;  // DMAX
  int angular_resolution = 0;      // ARES: steps in a full turn
  int first_step = 0;              // AMIN
  int last_step = 0;               // AMAX
  int front_step = 0;              // AFRT: the step pointing straight ahead
  int rpm = 0;                     // SCAN: motor speed

  // Geometry of a scan whose first value is `first_step` (cluster 1).
  [[nodiscard]] ScanGeometry geometry(int scan_first_step) const;
  friend bool operator==(const SensorParameters&, const SensorParameters&) = default;
};

// "KEY:value" pairs of a VV/PP/II reply, each line's checksum verified; the error names the first
// line that is not valid.
[[nodiscard]] Result<std::map<std::string, std::string>> parse_info_reply(const ScipResponse& reply);

// SensorParameters from a PP reply; the error names the missing or bad field.
[[nodiscard]] Result<SensorParameters> parse_parameters(const ScipResponse& reply);

}  // namespace ugvwatch::hokuyo
