#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "ugvwatch/tracking/odometry.hpp"

using namespace ugvwatch::tracking;

namespace {

struct Point {
  double x, y;
};

// A world point as seen from a pose.
Point in_frame(const Pose2& pose, Point world) {
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  const double dx = world.x - pose.x_m, dy = world.y - pose.y_m;
  return {c * dx + s * dy, -s * dx + c * dy};
}

}  // namespace

TEST_CASE("odometry: driving ahead and turning in place, in the previous pose's frame",
          "[tracking][odometry]") {
  const double quarter = std::numbers::pi / 2.0;
  const Odometry ahead = relative_motion({1.0, 2.0, quarter}, {1.0, 3.0, quarter});  // facing +y, 1 m on
  CHECK(ahead.dx_m == Approx(1.0));
  CHECK(ahead.dy_m == Approx(0.0).margin(1e-12));
  CHECK(ahead.dyaw_rad == Approx(0.0).margin(1e-12));
  const Odometry sideways = relative_motion({0.0, 0.0, quarter}, {1.0, 0.0, quarter});  // +x is to its right
  CHECK(sideways.dx_m == Approx(0.0).margin(1e-12));
  CHECK(sideways.dy_m == Approx(-1.0));
  const Odometry turn = relative_motion({0.0, 0.0, 3.0}, {0.0, 0.0, -3.0});  // across +-pi
  CHECK(turn.dyaw_rad == Approx(2.0 * std::numbers::pi - 6.0));
}

TEST_CASE("odometry: re-expressing a point with the relative motion equals seeing it from the new pose",
          "[tracking][odometry]") {
  const Pose2 from{2.0, -1.0, 0.4};
  const Pose2 to{2.3, -0.8, 0.65};
  const Point world{6.0, 3.0};
  const Point before = in_frame(from, world);
  const Odometry m = relative_motion(from, to);
  // The tracker's rule: p_new = R(-dyaw) (p_old - (dx, dy)).
  const double c = std::cos(m.dyaw_rad), s = std::sin(m.dyaw_rad);
  const double px = before.x - m.dx_m, py = before.y - m.dy_m;
  const Point after = in_frame(to, world);
  CHECK(c * px + s * py == Approx(after.x));
  CHECK(-s * px + c * py == Approx(after.y));
}

TEST_CASE("odometry: velocities integrate to a straight line or an arc", "[tracking][odometry]") {
  const Odometry straight = motion_from_velocity(1.2, 0.0, 0.5);
  CHECK(straight.dx_m == Approx(0.6));
  CHECK(straight.dy_m == 0.0);
  CHECK(straight.dyaw_rad == 0.0);
  // A quarter circle of radius 1 to the left ends at (1, 1), facing +y.
  const Odometry arc = motion_from_velocity(std::numbers::pi / 2.0, std::numbers::pi / 2.0, 1.0);
  CHECK(arc.dx_m == Approx(1.0));
  CHECK(arc.dy_m == Approx(1.0));
  CHECK(arc.dyaw_rad == Approx(std::numbers::pi / 2.0));
  // A yaw rate too small for sin(a)/a is continuous with the exact formula.
  const Odometry tiny = motion_from_velocity(1.0, 2e-7, 1.0);
  const Odometry small = motion_from_velocity(1.0, 2e-5, 1.0);
  CHECK(tiny.dx_m == Approx(1.0).epsilon(1e-12));
  CHECK(tiny.dy_m == Approx(1e-7).epsilon(1e-6));
  CHECK(small.dy_m == Approx(1e-5).epsilon(1e-6));
}
