// The k-th scan of a simulated scene as a replay offers it to the pipeline: 40 Hz, stamped from
// 1 s on, received one scan period after its start.
#pragma once

#include <cstdint>

#include "ugvwatch/scan.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"

namespace ugvwatch::testing {

inline constexpr std::int64_t kScanPeriodNs = 25'000'000;

inline Scan scene_scan(sim::SceneSimulator& scene, std::uint64_t k) {
  const auto t = 1'000'000'000 + static_cast<std::int64_t>(k) * kScanPeriodNs;
  auto s = scene.scan_at(static_cast<std::int64_t>(k) * kScanPeriodNs).scan;
  s.seq = k;
  s.host_ns = t;
  s.received_ns = t + kScanPeriodNs;
  return s;
}

}  // namespace ugvwatch::testing
