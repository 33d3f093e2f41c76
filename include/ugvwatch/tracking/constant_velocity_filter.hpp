// The Kalman filter of one person: constant velocity in the plane, state (x, y, vx, vy), driven by
// white acceleration held constant over each interval, observed in position only.
#pragma once

#include <Eigen/Core>

#include "ugvwatch/tracking/odometry.hpp"

namespace ugvwatch::tracking {

// A detection compared with the filter's prediction.
struct Innovation {
  Eigen::Vector2d residual = Eigen::Vector2d::Zero();    // detection - predicted position
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // S = H P H' + R
  double mahalanobis_squared = 0.0;                      // residual' S^-1 residual
  double log_det_covariance = 0.0;                       // ln det S
};

class ConstantVelocityFilter {
 public:
  using State = Eigen::Vector4d;       // x, y, vx, vy (m, m/s)
  using Covariance = Eigen::Matrix4d;  // of State

  // A track started at a detection: position variance that of the measurement, velocity zero with
  // standard deviation initial_speed_sigma in each axis.
  ConstantVelocityFilter(const Eigen::Vector2d& position, double measurement_sigma_m,
                         double initial_speed_sigma_mps);

  // Re-expresses the estimate in the frame of the laser after `motion` (rotation of positions,
  // velocities and covariance; a shift of positions). Velocities keep their meaning.
  void move_frame(const Odometry& motion);
  // Advances the estimate by dt_s > 0 seconds under a white acceleration of standard deviation
  // acceleration_sigma (Q = sigma^2 G G', G = [dt^2/2, dt]' per axis).
  void predict(double dt_s, double acceleration_sigma_mps2);
  [[nodiscard]] Innovation innovation(const Eigen::Vector2d& detection, double measurement_sigma_m) const;
  // Corrects the estimate with the detection the innovation was computed for (Joseph form, which
  // keeps the covariance symmetric and positive definite).
  void update(const Innovation& innovation, double measurement_sigma_m);

  [[nodiscard]] const State& state() const { return state_; }
  [[nodiscard]] const Covariance& covariance() const { return covariance_; }
  [[nodiscard]] Eigen::Vector2d position() const { return state_.head<2>(); }
  [[nodiscard]] Eigen::Vector2d velocity() const { return state_.tail<2>(); }

 private:
  State state_;
  Covariance covariance_;
};

}  // namespace ugvwatch::tracking
