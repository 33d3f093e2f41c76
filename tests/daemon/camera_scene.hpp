// The simulated scene that the daemon's camera tests film.
#pragma once

#include <cstdint>

#include "ugvwatch/sim/scenarios.hpp"

namespace ugvwatch::testing {

inline constexpr auto kCameraScene = sim::ScenarioKind::gym_static;
inline constexpr std::uint64_t kCameraSceneSeed = 4;
// Where the scene's walker crosses in front of the robot, inside the camera's view, for 6 s.
inline constexpr std::int64_t kCameraSceneStartNs = 30'000'000'000;

}  // namespace ugvwatch::testing
