#include "ugvwatch/sim/sensor_profile.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ugvwatch::sim {

hokuyo::SensorParameters utm30lx_ew_parameters() {
  hokuyo::SensorParameters p;
  p.model = "UTM-30LX-EW";
  p.min_range_mm = 23;
  p.max_range_mm = 60000;
  p.angular_resolution = 1440;
  p.first_step = 0;
  p.last_step = 1080;
  p.front_step = 540;
  p.rpm = 2400;
  return p;
}

hokuyo::SensorParameters steps_1024_parameters(int rpm) {
  auto p = utm30lx_ew_parameters();
  p.model = "URG-1024";
  p.angular_resolution = 1024;
  p.first_step = 128;
  p.last_step = 895;
  p.front_step = 512;
  p.rpm = rpm;
  return p;
}

void validate(const hokuyo::SensorParameters& s) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("simulated sensor: " + what); };
  if (s.model.empty() || s.model.find_first_of(";\n") != std::string::npos)
    fail("the model name must be non-empty, without ';' or a line break");
  if (s.angular_resolution < 4 || s.angular_resolution > 65536) fail("ARES must be 4..65536");
  if (s.first_step < 0 || s.first_step > s.last_step) fail("AMIN must be 0..AMAX");
  if (s.last_step - s.first_step >= s.angular_resolution)
    fail("AMIN..AMAX must span less than a turn (ARES)");
  if (s.last_step > 9999) fail("AMAX must be at most 9999 (4 digits in a scan command)");
  if (s.front_step < s.first_step || s.front_step > s.last_step) fail("AFRT must lie in AMIN..AMAX");
  if (s.rpm < 60 || s.rpm > 6000) fail("SCAN must be 60..6000 rpm");
  if (s.min_range_mm == 0 || s.min_range_mm >= s.max_range_mm) fail("DMIN must be positive and below DMAX");
  if (s.max_range_mm > 262143) fail("DMAX must fit a 3-character SCIP value (262143 mm)");
}

InfoFields parameter_fields(const hokuyo::SensorParameters& s) {
  return {{"MODL", s.model},
          {"DMIN", std::to_string(s.min_range_mm)},
          {"DMAX", std::to_string(s.max_range_mm)},
          {"ARES", std::to_string(s.angular_resolution)},
          {"AMIN", std::to_string(s.first_step)},
          {"AMAX", std::to_string(s.last_step)},
          {"AFRT", std::to_string(s.front_step)},
          {"SCAN", std::to_string(s.rpm)}};
}

InfoFields version_fields(const hokuyo::SensorParameters& s) {
  return {{"VEND", "Hokuyo Automatic Co.,Ltd."},
          {"PROD", "SOKUIKI Sensor " + s.model},
          {"FIRM", "1.1.5 (simulated)"},
          {"PROT", "SCIP 2.0"},
          {"SERI", "H0000001"}};
}

std::optional<hokuyo::SensorParameters> parameters_for_scans(const ScanGeometry& g, std::size_t beams,
                                                             double scans_per_second, std::string model) {
  if (!(g.angle_increment_rad > 0.0) || beams == 0 || !(scans_per_second > 0.0)) return std::nullopt;
  const double turn = 2.0 * std::numbers::pi / g.angle_increment_rad;
  const auto ares = static_cast<int>(std::lround(turn));
  if (std::abs(turn - ares) > 1e-3 * ares) return std::nullopt;
  hokuyo::SensorParameters p;
  p.model = std::move(model);
  p.angular_resolution = ares;
  p.front_step = ares / 2;
  const double first = g.angle_of_step0_rad / g.angle_increment_rad + g.first_step + p.front_step;
  p.first_step = static_cast<int>(std::lround(first));
  if (std::abs(first - p.first_step) > 0.05) return std::nullopt;  // a beam between two steps
  if (p.first_step < 0) {
    // A field of view that starts before AFRT - ARES / 2: put the front step where it fits.
    p.front_step -= p.first_step;
    p.first_step = 0;
  }
  p.last_step = p.first_step + static_cast<int>(beams) - 1;
  if (p.front_step > p.last_step) return std::nullopt;
  p.min_range_mm = std::max<std::uint32_t>(1, g.min_range_mm);
  p.max_range_mm = g.max_range_mm;
  p.rpm = static_cast<int>(std::lround(scans_per_second * 60.0));
  try {
    validate(p);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  return p;
}

}  // namespace ugvwatch::sim
