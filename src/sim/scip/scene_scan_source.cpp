#include "ugvwatch/sim/scene_scan_source.hpp"

#include <algorithm>

#include "ugvwatch/sim/scenarios.hpp"

namespace ugvwatch::sim {

namespace {
Scene scene_for(ScenarioKind kind, std::uint64_t seed, const hokuyo::SensorParameters& sensor) {
  Scene scene = make_scenario(kind, seed);
  scene.sensor.geometry = sensor.geometry(sensor.first_step);
  scene.sensor.beam_count = static_cast<std::size_t>(sensor.last_step - sensor.first_step + 1);
  scene.sensor.reference_reach_m = std::min(scene.sensor.reference_reach_m, sensor.max_range_mm / 1000.0);
  return scene;
}
}  // namespace

SceneScanSource::SceneScanSource(ScenarioKind kind, std::uint64_t seed, const hokuyo::SensorParameters& sensor,
                                 std::int64_t start_ns)
    : simulator_(scene_for(kind, seed, sensor), seed), start_ns_(start_ns) {}

bool SceneScanSource::fill(std::uint64_t scan_index, std::span<std::uint32_t> ranges_mm,
                           std::span<std::uint32_t> intensities) {
  const auto period = simulator_.geometry().scan_period_ns;
  const auto simulated = simulator_.scan_at(start_ns_ + static_cast<std::int64_t>(scan_index) * period);
  const auto& scan = simulated.scan;
  // The scene's sensor may be configured with fewer beams than the UTM's 1081: pad with SCIP error
  // code 1 ("no object in range"), as the sensor reports a beam that saw nothing.
  std::fill(ranges_mm.begin(), ranges_mm.end(), 1u);
  std::fill(intensities.begin(), intensities.end(), 0u);
  const auto offset = static_cast<std::size_t>(std::max(0, scan.geometry.first_step));
  for (std::size_t i = 0; i < scan.ranges_mm.size() && offset + i < ranges_mm.size(); ++i) {
    ranges_mm[offset + i] = scan.ranges_mm[i];
    if (i < scan.intensities.size()) intensities[offset + i] = scan.intensities[i];
  }
  return true;
}

}  // namespace ugvwatch::sim
