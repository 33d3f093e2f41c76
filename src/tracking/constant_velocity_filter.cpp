#include "ugvwatch/tracking/constant_velocity_filter.hpp"

#include <Eigen/LU>
#include <cmath>

namespace ugvwatch::tracking {

ConstantVelocityFilter::ConstantVelocityFilter(const Eigen::Vector2d& position, double measurement_sigma_m,
                                               double initial_speed_sigma_mps) {
  state_ << position, 0.0, 0.0;
  const double position_variance = measurement_sigma_m * measurement_sigma_m;
  const double velocity_variance = initial_speed_sigma_mps * initial_speed_sigma_mps;
  covariance_ = Eigen::Vector4d(position_variance, position_variance, velocity_variance, velocity_variance)
                    .asDiagonal();
}

void ConstantVelocityFilter::move_frame(const Odometry& motion) {
  // A point p in the previous frame is R' (p - t) in the new one, R the rotation by dyaw.
  const double c = std::cos(motion.dyaw_rad);
  const double s = std::sin(motion.dyaw_rad);
  Eigen::Matrix2d to_new;
  to_new << c, s, -s, c;
  Eigen::Matrix4d jacobian = Eigen::Matrix4d::Zero();
  jacobian.topLeftCorner<2, 2>() = to_new;
  jacobian.bottomRightCorner<2, 2>() = to_new;
  const Eigen::Vector2d translation(motion.dx_m, motion.dy_m);
  state_.head<2>() = to_new * (state_.head<2>() - translation);
  state_.tail<2>() = to_new * state_.tail<2>();
  covariance_ = jacobian * covariance_ * jacobian.transpose();
}

void ConstantVelocityFilter::predict(double dt_s, double acceleration_sigma_mps2) {
  Eigen::Matrix4d transition = Eigen::Matrix4d::Identity();
  transition(0, 2) = dt_s;
  transition(1, 3) = dt_s;
  const double q = acceleration_sigma_mps2 * acceleration_sigma_mps2;
  const double dt2 = dt_s * dt_s;
  const double pp = q * dt2 * dt2 / 4.0;
  const double pv = q * dt2 * dt_s / 2.0;
  const double vv = q * dt2;
  Eigen::Matrix4d noise;
  noise << pp, 0.0, pv, 0.0,  //
      0.0, pp, 0.0, pv,       //
      pv, 0.0, vv, 0.0,       //
      0.0, pv, 0.0, vv;
  state_ = transition * state_;
  covariance_ = transition * covariance_ * transition.transpose() + noise;
}

Innovation ConstantVelocityFilter::innovation(const Eigen::Vector2d& detection,
                                              double measurement_sigma_m) const {
  Innovation out;
  out.residual = detection - state_.head<2>();
  out.covariance = covariance_.topLeftCorner<2, 2>();
  out.covariance.diagonal().array() += measurement_sigma_m * measurement_sigma_m;
  out.mahalanobis_squared = out.residual.dot(out.covariance.inverse() * out.residual);
  out.log_det_covariance = std::log(out.covariance.determinant());
  return out;
}

void ConstantVelocityFilter::update(const Innovation& innovation, double measurement_sigma_m) {
  // K = P H' S^-1 with H = [I 0]: P H' is the first two columns of P.
  const Eigen::Matrix<double, 4, 2> gain = covariance_.leftCols<2>() * innovation.covariance.inverse();
  state_ += gain * innovation.residual;
  Eigen::Matrix4d i_minus_kh = Eigen::Matrix4d::Identity();
  i_minus_kh.leftCols<2>() -= gain;
  const double r = measurement_sigma_m * measurement_sigma_m;
  covariance_ = i_minus_kh * covariance_ * i_minus_kh.transpose() + r * gain * gain.transpose();
}

}  // namespace ugvwatch::tracking
