// Serves the scans of a simulated scene to the simulated sensor: scan k is the scene at
// start + k × the scan period (start: where in the scene's timeline the sensor boots).
#pragma once

#include <cstdint>
#include <memory>

#include "ugvwatch/hokuyo/sensor_info.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"
#include "ugvwatch/sim/simulated_sensor.hpp"

namespace ugvwatch::sim {

class SceneScanSource final : public ScanSource {
 public:
  SceneScanSource(ScenarioKind kind, std::uint64_t seed, std::int64_t start_ns = 0)
      : simulator_(kind, seed), start_ns_(start_ns) {}
  explicit SceneScanSource(SceneSimulator simulator) : simulator_(std::move(simulator)) {}
  // The scene seen by another scanner: its steps, resolution, range and scan period.
  SceneScanSource(ScenarioKind kind, std::uint64_t seed, const hokuyo::SensorParameters& sensor,
                  std::int64_t start_ns = 0);

  bool fill(std::uint64_t scan_index, std::span<std::uint32_t> ranges_mm,
            std::span<std::uint32_t> intensities) override;

  [[nodiscard]] const SceneSimulator& simulator() const { return simulator_; }

 private:
  SceneSimulator simulator_;
  std::int64_t start_ns_ = 0;
};

}  // namespace ugvwatch::sim
