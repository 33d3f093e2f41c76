// Calibration results written as `[calibration]` fragments of the configuration file: the keys,
// units and conventions of config::CalibrationSettings, so that the text can be pasted into (or
// loaded as) a ugvwatch.toml.
#pragma once

#include <string>
#include <string_view>

#include "ugvwatch/calibration/extrinsic_calibration.hpp"
#include "ugvwatch/calibration/intrinsics.hpp"

namespace ugvwatch::calibration {

// `comment` goes first, each of its lines prefixed with "# ".
[[nodiscard]] std::string intrinsics_toml(const Intrinsics& intrinsics, std::string_view comment = {});
[[nodiscard]] std::string extrinsics_toml(const Extrinsics& extrinsics, std::string_view comment = {});

// A TOML float literal that reads back as the same double ("1.0", "0.1", "-2.5e-07").
[[nodiscard]] std::string toml_float(double value);

}  // namespace ugvwatch::calibration
