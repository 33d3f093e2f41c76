// The robot's planar motion between two scans, as the tracker takes it: where the laser is now,
// seen from where it was at the previous scan.
#pragma once

namespace ugvwatch::tracking {

// This scan's laser pose in the previous scan's laser frame (REP-103: x forward, y left, yaw
// counter-clockwise): its origin at (dx_m, dy_m), its x axis turned by dyaw_rad. A robot driving
// straight ahead by 0.1 m is {0.1, 0, 0}; one turning on the spot to its left, {0, 0, +angle}.
struct Odometry {
  double dx_m = 0.0;
  double dy_m = 0.0;
  double dyaw_rad = 0.0;
  friend bool operator==(const Odometry&, const Odometry&) = default;
};

// A planar pose in a fixed frame (odometry, map or simulator world).
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

// The motion from pose `from` to pose `to` (both of the laser, in one fixed frame), in `from`'s frame.
[[nodiscard]] Odometry relative_motion(const Pose2& from, const Pose2& to);

// The motion of a robot that kept a constant forward speed and yaw rate for dt_s seconds (an arc,
// or a straight line when the yaw rate is zero), for odometry given as velocities.
[[nodiscard]] Odometry motion_from_velocity(double speed_mps, double yaw_rate_rps, double dt_s);

}  // namespace ugvwatch::tracking
