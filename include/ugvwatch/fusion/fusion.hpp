// Detector-level fusion of the calibrated laser and camera probabilities (paper §6.2): both
// sensors get the same weight; the Bayes rule is the independent likelihood pool with a uniform
// prior. A cluster the camera did not see keeps its laser probability.
#pragma once

#include <optional>

#include "ugvwatch/fusion/fusion_rule.hpp"

namespace ugvwatch::fusion {

[[nodiscard]] double fuse(FusionRule rule, double p_laser, std::optional<double> p_camera);

}  // namespace ugvwatch::fusion
