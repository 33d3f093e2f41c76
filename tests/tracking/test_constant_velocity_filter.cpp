#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "ugvwatch/tracking/constant_velocity_filter.hpp"

using namespace ugvwatch::tracking;

TEST_CASE("Kalman: a prediction moves the mean and grows the covariance as the model says",
          "[tracking][kalman]") {
  const double sm = 0.1, sv = 1.5, sa = 2.0, dt = 0.04;
  ConstantVelocityFilter f(Eigen::Vector2d(3.0, -1.0), sm, sv);
  CHECK(f.velocity().isZero());
  f.predict(dt, sa);
  CHECK(f.position().isApprox(Eigen::Vector2d(3.0, -1.0)));
  // F P0 F' + Q with P0 = diag(sm^2, sm^2, sv^2, sv^2), worked out by hand per axis.
  const double q = sa * sa;
  const double pxx = sm * sm + dt * dt * sv * sv + q * std::pow(dt, 4) / 4.0;
  const double pxv = dt * sv * sv + q * std::pow(dt, 3) / 2.0;
  const double pvv = sv * sv + q * dt * dt;
  const auto& p = f.covariance();
  CHECK(p(0, 0) == Approx(pxx));
  CHECK(p(1, 1) == Approx(pxx));
  CHECK(p(0, 2) == Approx(pxv));
  CHECK(p(2, 0) == Approx(pxv));
  CHECK(p(1, 3) == Approx(pxv));
  CHECK(p(2, 2) == Approx(pvv));
  CHECK(p(0, 1) == 0.0);
  CHECK(p(0, 3) == 0.0);
}

TEST_CASE("Kalman: an update weighs prediction and detection by their variances", "[tracking][kalman]") {
  const double sm = 0.1;
  ConstantVelocityFilter f(Eigen::Vector2d(0.0, 0.0), sm, 1.0);
  f.predict(0.1, 1.0);
  const double prior = f.covariance()(0, 0);
  const double prior_xv = f.covariance()(0, 2);
  const Eigen::Vector2d z(0.3, -0.2);
  const Innovation in = f.innovation(z, sm);
  const double s = prior + sm * sm;
  CHECK(in.residual.isApprox(z));
  CHECK(in.covariance(0, 0) == Approx(s));
  CHECK(in.mahalanobis_squared == Approx((0.09 + 0.04) / s));
  CHECK(in.log_det_covariance == Approx(2.0 * std::log(s)));
  f.update(in, sm);
  // Axes are independent here: the scalar Kalman gain prior / (prior + R) per axis.
  CHECK(f.position().x() == Approx(0.3 * prior / s));
  CHECK(f.position().y() == Approx(-0.2 * prior / s));
  CHECK(f.velocity().x() == Approx(0.3 * prior_xv / s));
  CHECK(f.covariance()(0, 0) == Approx(prior * sm * sm / s));
  CHECK(f.covariance().isApprox(f.covariance().transpose()));
}

TEST_CASE("Kalman: moving the frame rotates and shifts the estimate", "[tracking][kalman]") {
  ConstantVelocityFilter f(Eigen::Vector2d(2.0, 0.0), 0.1, 1.0);
  f.predict(1.0, 0.0);  // no process noise: a plain constant-velocity step of a standing track
  Eigen::Vector4d x = f.state();
  REQUIRE(x.isApprox(Eigen::Vector4d(2.0, 0.0, 0.0, 0.0)));
  // Give it a velocity of +y by updating with a detection to the left, then move the frame: the robot
  // drove 1 m ahead and turned a quarter to the left.
  f.update(f.innovation(Eigen::Vector2d(2.0, 1.0), 0.1), 0.1);
  const Eigen::Vector4d before = f.state();
  const Eigen::Matrix4d p_before = f.covariance();
  f.move_frame({1.0, 0.0, std::numbers::pi / 2.0});
  // A point (px, py) ahead-left becomes, seen from (1, 0) facing +y: (py, -(px - 1)).
  CHECK(f.state()(0) == Approx(before(1)));
  CHECK(f.state()(1) == Approx(-(before(0) - 1.0)));
  CHECK(f.state()(2) == Approx(before(3)));
  CHECK(f.state()(3) == Approx(-before(2)).margin(1e-12));
  // Variances follow the axes: x now is the old y.
  CHECK(f.covariance()(0, 0) == Approx(p_before(1, 1)));
  CHECK(f.covariance()(1, 1) == Approx(p_before(0, 0)));
  CHECK(f.covariance()(2, 2) == Approx(p_before(3, 3)));
  CHECK(f.covariance().trace() == Approx(p_before.trace()));
}
