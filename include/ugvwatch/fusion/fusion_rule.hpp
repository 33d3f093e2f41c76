// How P_laser and P_camera combine into one P (docs/design.md, fusion).
#pragma once

namespace ugvwatch::fusion {

enum class FusionRule { max, mean, bayes };

}  // namespace ugvwatch::fusion
