#include "ugvwatch/tracking/odometry.hpp"

#include <cmath>
#include <numbers>

namespace ugvwatch::tracking {

Odometry relative_motion(const Pose2& from, const Pose2& to) {
  const double c = std::cos(from.yaw_rad);
  const double s = std::sin(from.yaw_rad);
  const double wx = to.x_m - from.x_m;
  const double wy = to.y_m - from.y_m;
  return {c * wx + s * wy, -s * wx + c * wy,
          std::remainder(to.yaw_rad - from.yaw_rad, 2.0 * std::numbers::pi)};
}

Odometry motion_from_velocity(double speed_mps, double yaw_rate_rps, double dt_s) {
  const double dyaw = yaw_rate_rps * dt_s;
  const double distance = speed_mps * dt_s;
  // The chord of the arc: length 2 r sin(dyaw / 2) along the mean heading dyaw / 2. For small
  // turns sin(a)/a -> 1, taken from its series to avoid 0/0.
  const double half = 0.5 * dyaw;
  const double chord_per_distance = std::abs(half) < 1e-6 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double chord = distance * chord_per_distance;
  return {chord * std::cos(half), chord * std::sin(half), dyaw};
}

}  // namespace ugvwatch::tracking
