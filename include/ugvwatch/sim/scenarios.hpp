// The seeded scenarios modelled on the data sets of Fotiadis et al. 2013, Section 7.3 / Table 3.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "ugvwatch/sim/scene.hpp"

namespace ugvwatch::sim {

enum class ScenarioKind {
  walls_and_cylinders,  // a small room, three cylinders, a low box, one walker; static robot
  gym_static,           // 30 x 20 m gymnasium, static robot, one person at a time on a route
  gym_moving,           // gymnasium, robot at 0.25-0.50 m/s, several walkers, crossings, standers
  outdoor_moving,       // campus: facades, trees, bushes, poles, cars, benches; robot 0.50-0.75 m/s
};

std::string_view to_string(ScenarioKind kind);
// The scene as the reports head it, e.g. "Gymnasium, static robot".
std::string_view title(ScenarioKind kind);
// The title of a scenario named as to_string gives it; any other scene name is its own title.
std::string scene_title(std::string_view scene);
// Accepts the names to_string gives; nullopt for anything else.
std::optional<ScenarioKind> scenario_from_string(std::string_view name);

// The same kind and seed give the same scene, on any platform with an IEEE-754 libm.
Scene make_scenario(ScenarioKind kind, std::uint64_t seed);

}  // namespace ugvwatch::sim
