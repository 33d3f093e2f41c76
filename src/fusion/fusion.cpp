#include "ugvwatch/fusion/fusion.hpp"

#include <algorithm>

namespace ugvwatch::fusion {

double fuse(FusionRule rule, double p_laser, std::optional<double> p_camera) {
  if (!p_camera) return p_laser;
  const double l = std::clamp(p_laser, 0.0, 1.0);
  const double c = std::clamp(*p_camera, 0.0, 1.0);
  switch (rule) {
    case FusionRule::max: return std::max(l, c);
    case FusionRule::mean: return (l + c) / 2.0;
    case FusionRule::bayes: {
      // Eq. 8–9: the product of the "person" likelihoods over the sum over both states.
      const double person = l * c;
      const double nobody = (1.0 - l) * (1.0 - c);
      // Certain and opposite opinions (1 and 0) carry no information either way.
      return person + nobody > 0.0 ? person / (person + nobody) : 0.5;
    }
  }
  return p_laser;
}

}  // namespace ugvwatch::fusion
