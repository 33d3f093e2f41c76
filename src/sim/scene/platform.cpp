#include "ugvwatch/sim/platform.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ugvwatch/sim/random.hpp"

namespace ugvwatch::sim {
namespace {

constexpr double kFullTurnRad = 2.0 * std::numbers::pi;

bool finite_non_negative(double v) {
  return std::isfinite(v) && v >= 0.0;
}

}  // namespace

RobotTrajectory RobotTrajectory::stationary(Vec2 position, double yaw_rad) {
  RobotTrajectory t;
  t.rest_position_ = position;
  t.rest_yaw_ = yaw_rad;
  return t;
}

RobotTrajectory RobotTrajectory::loop(std::vector<Vec2> waypoints, DriveLimits limits) {
  if (waypoints.size() < 2)
    throw std::invalid_argument("RobotTrajectory::loop: needs at least two waypoints");
  if (!(limits.cruise_speed_mps > 0.0) || !(limits.acceleration_mps2 > 0.0) || !(limits.turn_rate_rps > 0.0))
    throw std::invalid_argument("RobotTrajectory::loop: speed, acceleration and turn rate must be positive");
  RobotTrajectory traj;
  const std::size_t n = waypoints.size();
  auto heading = [&](std::size_t i) {
    const Vec2 d = waypoints[(i + 1) % n] - waypoints[i];
    return std::atan2(d.y, d.x);
  };
  double t = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 from = waypoints[i];
    const double distance = norm(waypoints[(i + 1) % n] - from);
    if (!(distance > 0.0))
      throw std::invalid_argument("RobotTrajectory::loop: waypoints " + std::to_string(i) + " and " +
                                  std::to_string((i + 1) % n) + " coincide");
    const double yaw = heading(i);
    // Trapezoidal speed profile, triangular when the leg is too short to reach cruise speed.
    const double a = limits.acceleration_mps2;
    const double cruise = std::min(limits.cruise_speed_mps, std::sqrt(a * distance));
    const double t_ramp = cruise / a;
    const double t_cruise = (distance - cruise * t_ramp) / cruise;
    const double duration = 2.0 * t_ramp + t_cruise;
    traj.motions_.push_back(Motion{t, duration, from, yaw, yaw, distance, cruise, a, false});
    traj.driving_.push_back(Interval{t, t + duration, distance});
    traj.steps_.push_back({t, a});
    if (t_cruise > 1e-9) {
      traj.steps_.push_back({t + t_ramp, -a});
      traj.steps_.push_back({t + t_ramp + t_cruise, -a});
    } else {
      traj.steps_.push_back({t + t_ramp, -2.0 * a});
    }
    traj.steps_.push_back({t + duration, a});
    t += duration;
    // Turn on the spot towards the next leg (after the last leg: towards the first one, closing the loop).
    const double next_yaw = heading((i + 1) % n);
    const double turn = std::remainder(next_yaw - yaw, kFullTurnRad);
    const double turn_time = std::abs(turn) / limits.turn_rate_rps;
    if (turn_time > 0.0) {
      traj.motions_.push_back(
          Motion{t, turn_time, waypoints[(i + 1) % n], yaw, yaw + turn, 0.0, 0.0, 0.0, true});
      t += turn_time;
    }
  }
  traj.period_ = t;
  traj.rest_position_ = waypoints.front();
  traj.rest_yaw_ = heading(0);
  // The deceleration end of the last leg and the start of the first coincide modulo the period only
  // if there is no turn; keep the steps sorted either way.
  std::sort(traj.steps_.begin(), traj.steps_.end(),
            [](const AccelerationStep& x, const AccelerationStep& y) { return x.t_s < y.t_s; });
  for (auto& s : traj.steps_)
    if (s.t_s >= traj.period_) s.t_s -= traj.period_;
  std::sort(traj.steps_.begin(), traj.steps_.end(),
            [](const AccelerationStep& x, const AccelerationStep& y) { return x.t_s < y.t_s; });
  return traj;
}

RobotPose RobotTrajectory::pose_in(const Motion& m, double tau) const {
  RobotPose pose;
  tau = std::clamp(tau, 0.0, m.duration);
  if (m.is_turn) {
    const double rate = (m.yaw_to - m.yaw_from) / m.duration;
    pose.position = m.from;
    pose.yaw_rad = std::remainder(m.yaw_from + rate * tau, kFullTurnRad);
    pose.yaw_rate_rps = rate;
    return pose;
  }
  const double t_ramp = m.cruise / m.accel;
  double s = 0.0;
  if (tau < t_ramp) {
    s = 0.5 * m.accel * tau * tau;
    pose.speed_mps = m.accel * tau;
    pose.acceleration_mps2 = m.accel;
  } else if (tau < m.duration - t_ramp) {
    s = 0.5 * m.cruise * t_ramp + m.cruise * (tau - t_ramp);
    pose.speed_mps = m.cruise;
  } else {
    const double left = m.duration - tau;
    s = m.distance - 0.5 * m.accel * left * left;
    pose.speed_mps = m.accel * left;
    pose.acceleration_mps2 = -m.accel;
  }
  pose.position = m.from + s * unit_vector(m.yaw_from);
  pose.yaw_rad = m.yaw_from;
  return pose;
}

RobotPose RobotTrajectory::pose_at(double t_s) const {
  if (motions_.empty()) {
    RobotPose rest;
    rest.position = rest_position_;
    rest.yaw_rad = rest_yaw_;
    return rest;
  }
  const double tau = t_s - period_ * std::floor(t_s / period_);
  auto it = std::upper_bound(motions_.begin(), motions_.end(), tau,
                             [](double t, const Motion& m) { return t < m.t_start; });
  const Motion& m = *(it == motions_.begin() ? it : it - 1);
  return pose_in(m, tau - m.t_start);
}

PlatformAttitude::PlatformAttitude(const RobotTrajectory& trajectory, AttitudeParams params,
                                   std::uint64_t seed)
    : params_(std::move(params)), period_(trajectory.period_s()) {
  auto check = [](double v, const char* name) {
    if (!finite_non_negative(v))
      throw std::invalid_argument(std::string("attitude: ") + name + " must be finite and >= 0");
  };
  check(params_.pitch_per_acceleration, "pitch_per_acceleration");
  check(params_.suspension_frequency_hz, "suspension_frequency_hz");
  check(params_.vibration_reference_speed_mps, "vibration_reference_speed_mps");
  check(params_.roll_ratio, "roll_ratio");
  check(params_.bumps_per_metre, "bumps_per_metre");
  check(params_.bump_amplitude_rad, "bump_amplitude_rad");
  if (!std::isfinite(params_.mount_pitch_rad) || !std::isfinite(params_.mount_roll_rad))
    throw std::invalid_argument("attitude: mount_pitch_rad and mount_roll_rad must be finite");
  if (!(params_.suspension_frequency_hz > 0.0))
    throw std::invalid_argument("attitude: suspension_frequency_hz must be > 0");
  if (!(params_.suspension_damping_ratio > 0.0 && params_.suspension_damping_ratio < 1.0))
    throw std::invalid_argument("attitude: suspension_damping_ratio must be in (0, 1)");
  if (!(params_.vibration_reference_speed_mps > 0.0))
    throw std::invalid_argument("attitude: vibration_reference_speed_mps must be > 0");
  for (const auto& v : params_.vibration) {
    check(v.amplitude_rad, "vibration amplitude");
    check(v.frequency_hz, "vibration frequency");
  }

  Rng rng(hash_combine(seed, 0xa771u));
  for (std::size_t i = 0; i < params_.vibration.size(); ++i) {
    vibration_phase_.push_back(rng.uniform(0.0, kFullTurnRad));
    roll_phase_.push_back(rng.uniform(0.0, kFullTurnRad));
  }
  for (const auto& step : trajectory.acceleration_steps())
    events_.push_back(Event{step.t_s, -params_.pitch_per_acceleration * step.delta_mps2, 0.0, 0.0});
  if (params_.bumps_per_metre > 0.0 && params_.bump_amplitude_rad > 0.0) {
    // The terrain is the same on every lap, so bumps are drawn once per period.
    for (const auto& drive : trajectory.driving_intervals()) {
      const double duration = drive.t_end - drive.t_start;
      if (duration <= 0.0) continue;
      const double rate = params_.bumps_per_metre * drive.distance_m / duration;  // per second
      double t = drive.t_start;
      while (true) {
        t += -std::log(1.0 - rng.uniform()) / rate;
        if (t >= drive.t_end) break;
        const double sign = rng.bernoulli(0.5) ? 1.0 : -1.0;
        const double kick = sign * params_.bump_amplitude_rad * rng.uniform(0.3, 1.0);
        const double roll = params_.roll_ratio * params_.bump_amplitude_rad * rng.uniform(-1.0, 1.0);
        events_.push_back(Event{t, 0.0, kick, roll});
      }
    }
  }
  std::sort(events_.begin(), events_.end(), [](const Event& a, const Event& b) { return a.t_s < b.t_s; });
}

double PlatformAttitude::transient(double tau, const Event& e, double& roll) const {
  const double wn = kFullTurnRad * params_.suspension_frequency_hz;
  const double zeta = params_.suspension_damping_ratio;
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const double decay = std::exp(-zeta * wn * tau);
  const double c = std::cos(wd * tau);
  const double s = std::sin(wd * tau);
  roll += e.roll_kick * decay * s;
  // A step in acceleration moves the body's equilibrium; until it settles the body lags behind it
  // (second-order step response), and a bump is an impulse.
  return -e.pitch_step * decay * (c + zeta * wn / wd * s) + e.pitch_kick * decay * s;
}

Attitude PlatformAttitude::attitude_at(double t_s, const RobotPose& pose) const {
  Attitude att;
  att.pitch_rad = params_.mount_pitch_rad - params_.pitch_per_acceleration * pose.acceleration_mps2;
  att.roll_rad = params_.mount_roll_rad;
  const double speed_factor = std::abs(pose.speed_mps) / params_.vibration_reference_speed_mps;
  for (std::size_t i = 0; i < params_.vibration.size(); ++i) {
    const auto& v = params_.vibration[i];
    att.pitch_rad +=
        speed_factor * v.amplitude_rad * std::sin(kFullTurnRad * v.frequency_hz * t_s + vibration_phase_[i]);
    att.roll_rad += params_.roll_ratio * speed_factor * v.amplitude_rad *
                    std::sin(kFullTurnRad * v.frequency_hz * t_s + roll_phase_[i]);
  }
  if (events_.empty() || period_ <= 0.0) return att;
  const double settle_s =
      std::log(1e4) / (params_.suspension_damping_ratio * kFullTurnRad * params_.suspension_frequency_hz);
  const double tau = t_s - period_ * std::floor(t_s / period_);
  for (int lap = 0;; ++lap) {
    const double shift = lap * period_;
    if (tau + shift - period_ > settle_s) break;
    // Only events of the last settle_s seconds still matter.
    const double newest = tau + shift;
    auto first = std::lower_bound(events_.begin(), events_.end(), newest - settle_s,
                                  [](const Event& e, double t) { return e.t_s < t; });
    for (auto it = first; it != events_.end() && it->t_s <= newest; ++it)
      att.pitch_rad += transient(newest - it->t_s, *it, att.roll_rad);
  }
  return att;
}

}  // namespace ugvwatch::sim
