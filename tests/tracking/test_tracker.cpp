#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include "ugvwatch/config/config.hpp"
#include "ugvwatch/tracking/tracker.hpp"
#include "ugvwatch/wiring/tracking_options.hpp"

using namespace ugvwatch;
using namespace ugvwatch::tracking;

namespace {

constexpr std::int64_t kPeriodNs = 25'000'000;  // 40 Hz
constexpr double kPeriodS = 0.025;

TrackerParams default_params() {
  return wiring::tracker_params(config::TrackingSettings{});
}

struct Noise {
  explicit Noise(std::uint64_t seed, double sigma) : rng(seed), normal(0.0, sigma) {}
  Detection at(double x, double y) { return {x + normal(rng), y + normal(rng), 0.9}; }
  std::mt19937_64 rng;
  std::normal_distribution<double> normal;
};

// The steady-state posterior variance of the velocity of one axis of the filter, from the Riccati
// recursion written out in scalars (independent of the filter's matrices): this is what the noise
// allows the velocity to be known to.
double steady_state_velocity_sigma(const TrackerParams& p, double dt) {
  const double r = p.measurement_noise_m * p.measurement_noise_m;
  const double q = p.process_noise_mps2 * p.process_noise_mps2;
  double pxx = r, pxv = 0.0, pvv = p.initial_speed_sigma_mps * p.initial_speed_sigma_mps;
  for (int i = 0; i < 5000; ++i) {
    const double xx = pxx + 2.0 * dt * pxv + dt * dt * pvv + q * std::pow(dt, 4) / 4.0;
    const double xv = pxv + dt * pvv + q * std::pow(dt, 3) / 2.0;
    const double vv = pvv + q * dt * dt;
    const double s = xx + r;
    pxx = xx - xx * xx / s;
    pxv = xv - xx * xv / s;
    pvv = vv - xv * xv / s;
  }
  return std::sqrt(pvv);
}

}  // namespace

TEST_CASE("tracker: a track is reported from its confirm_hits-th consecutive detection on",
          "[tracking][tracker]") {
  Tracker tracker(default_params());  // confirm_hits = 3
  const std::vector<Detection> one{{4.0, 1.0, 0.8}};
  for (int cycle = 1; cycle <= 5; ++cycle) {
    const TrackerOutput& out = tracker.update(cycle * kPeriodNs, one);
    REQUIRE(out.detections.size() == 1);
    if (cycle < 3) {
      CHECK_FALSE(out.detections[0].tracked());
      CHECK(out.tracks.empty());
    } else {
      CHECK(out.detections[0].track_id == 1);
      REQUIRE(out.tracks.size() == 1);
      CHECK(out.tracks[0].id == 1);
      CHECK(out.tracks[0].age == cycle - 1);
      CHECK(out.tracks[0].hits == cycle);
      CHECK(out.tracks[0].misses == 0);
      CHECK(out.tracks[0].probability == 0.8);
    }
  }
}

TEST_CASE("tracker: with confirm_hits = 1 a detection is tracked at once", "[tracking][tracker]") {
  TrackerParams p = default_params();
  p.confirm_hits = 1;
  Tracker tracker(p);
  const std::vector<Detection> one{{4.0, 1.0, 0.8}};
  const TrackerOutput& out = tracker.update(0, one);
  CHECK(out.detections[0].track_id == 1);
  CHECK(out.detections[0].vx_mps == 0.0);
  CHECK(out.tracks.size() == 1);
}

TEST_CASE("tracker: a tentative track missed once is gone, its successor has a new id",
          "[tracking][tracker]") {
  Tracker tracker(default_params());
  const std::vector<Detection> one{{4.0, 1.0, 0.8}};
  tracker.update(1 * kPeriodNs, one);
  tracker.update(2 * kPeriodNs, one);
  CHECK(tracker.track_count() == 1);
  tracker.update(3 * kPeriodNs, {});  // the third hit does not come
  CHECK(tracker.track_count() == 0);
  for (int cycle = 4; cycle <= 5; ++cycle)
    CHECK_FALSE(tracker.update(cycle * kPeriodNs, one).detections[0].tracked());
  CHECK(tracker.update(6 * kPeriodNs, one).detections[0].track_id == 2);
}

TEST_CASE("tracker: one spurious detection is never confirmed nor reported", "[tracking][tracker]") {
  Tracker tracker(default_params());
  Noise noise(7, 0.05);
  for (int cycle = 0; cycle < 80; ++cycle) {
    std::vector<Detection> detections{noise.at(5.0 + 1.0 * cycle * kPeriodS, -2.0)};
    if (cycle == 40) detections.push_back({2.0, 3.0, 0.99});  // a clutter blob for one scan
    const TrackerOutput& out = tracker.update(cycle * kPeriodNs, detections);
    if (cycle == 40) CHECK_FALSE(out.detections[1].tracked());
    REQUIRE(out.tracks.size() == (cycle >= 2 ? 1u : 0u));
    if (cycle >= 2) CHECK(out.tracks[0].id == 1);
    if (cycle == 41) CHECK(tracker.track_count() == 1);
  }
}

TEST_CASE("tracker: a person occluded for fewer than delete_misses scans keeps the id",
          "[tracking][tracker]") {
  const TrackerParams p = default_params();
  const int occluded = p.delete_misses - 1;
  Tracker tracker(p);
  Noise noise(11, 0.05);
  const double vx = 1.2, vy = -0.4;
  std::optional<std::uint64_t> id;
  for (int cycle = 0; cycle < 200; ++cycle) {
    const double t = cycle * kPeriodS;
    const bool hidden = cycle >= 100 && cycle < 100 + occluded;
    std::vector<Detection> detections;
    if (!hidden) detections.push_back(noise.at(3.0 + vx * t, 2.0 + vy * t));
    const TrackerOutput& out = tracker.update(cycle * kPeriodNs, detections);
    if (cycle == 2) id = out.detections[0].track_id;
    if (cycle < 2) continue;
    REQUIRE(out.tracks.size() == 1);
    CHECK(out.tracks[0].id == *id);
    if (hidden) {
      CHECK(out.tracks[0].misses == cycle - 99);
    } else {
      CHECK(out.detections[0].track_id == *id);
      CHECK(out.tracks[0].misses == 0);
    }
  }
  CHECK(*id == 1);
}

TEST_CASE("tracker: a confirmed track is deleted at its delete_misses-th miss in a row",
          "[tracking][tracker]") {
  TrackerParams p = default_params();
  p.delete_misses = 5;
  Tracker tracker(p);
  const std::vector<Detection> one{{4.0, 1.0, 0.8}};
  int cycle = 0;
  for (; cycle < 10; ++cycle) tracker.update(cycle * kPeriodNs, one);
  for (int miss = 1; miss <= 5; ++miss, ++cycle) {
    const TrackerOutput& out = tracker.update(cycle * kPeriodNs, {});
    if (miss < 5) {
      REQUIRE(out.tracks.size() == 1);
      CHECK(out.tracks[0].misses == miss);
    } else {
      CHECK(out.tracks.empty());
      CHECK(tracker.track_count() == 0);
    }
  }
  // The person back at the same place is a new track: ids are not reused.
  for (int k = 0; k < 3; ++k, ++cycle) tracker.update(cycle * kPeriodNs, one);
  CHECK(tracker.output().detections[0].track_id == 2);
}

TEST_CASE("tracker: two people crossing keep their ids", "[tracking][tracker]") {
  // They walk an X at 1.27 m/s each, passing 0.3 m apart, so that near the crossing each detection
  // lies inside both tracks' gates and the association, not the gate, keeps them apart. The
  // detections scatter 0.03 m: the wrong pairing at the closest point is 3.5 sigma away.
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    INFO("seed " << seed);
    Tracker tracker(default_params());
    Noise noise(seed, 0.03);
    std::optional<std::uint64_t> id_a, id_b;
    for (int cycle = 0; cycle < 200; ++cycle) {
      const double t = cycle * kPeriodS;
      const Detection a = noise.at(4.0 + 0.9 * t, -2.0 + 0.9 * t);
      const Detection b = noise.at(4.3 + 0.9 * t, 2.0 - 0.9 * t);
      // In the laser's order, by bearing, which flips as they cross: the order says nothing of who is who.
      const bool a_first = std::atan2(a.y_m, a.x_m) < std::atan2(b.y_m, b.x_m);
      const std::vector<Detection> detections{a_first ? a : b, a_first ? b : a};
      const TrackerOutput& out = tracker.update(cycle * kPeriodNs, detections);
      const std::uint64_t label_a = out.detections[a_first ? 0 : 1].track_id;
      const std::uint64_t label_b = out.detections[a_first ? 1 : 0].track_id;
      if (cycle == 2) {
        id_a = label_a;
        id_b = label_b;
        REQUIRE(*id_a != kNoTrack);
        REQUIRE(*id_b != kNoTrack);
        REQUIRE(*id_a != *id_b);
      }
      if (cycle < 2) continue;
      REQUIRE(label_a == *id_a);
      REQUIRE(label_b == *id_b);
      REQUIRE(out.tracks.size() == 2);
    }
  }
}

TEST_CASE("tracker: a constant velocity is recovered within what the noise allows", "[tracking][tracker]") {
  const TrackerParams p = default_params();
  const double sigma_v = steady_state_velocity_sigma(p, kPeriodS);
  // 3 sigma per axis; with these parameters sigma_v is about 0.17 m/s.
  const double bound = 3.0 * sigma_v;
  REQUIRE(bound < 0.6);
  const double vx = -0.8, vy = 1.1;
  int steady_checks = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Tracker tracker(p);
    Noise noise(100 + seed, p.measurement_noise_m);  // detections as noisy as the tracker assumes
    constexpr int kSettle = 200;                     // 5 s, many filter time constants
    for (int cycle = 0; cycle < 400; ++cycle) {
      const double t = cycle * kPeriodS;
      const std::vector<Detection> d{noise.at(6.0 + vx * t, -3.0 + vy * t)};
      const TrackerOutput& out = tracker.update(cycle * kPeriodNs, d);
      if (cycle < kSettle) continue;
      INFO("seed " << seed << " cycle " << cycle);
      // The track, not this detection: one detection in a thousand falls outside the 99.9% gate.
      REQUIRE(out.tracks.size() == 1);
      REQUIRE(out.tracks[0].id == 1);
      CHECK(std::abs(out.tracks[0].velocity.x() - vx) < bound);
      CHECK(std::abs(out.tracks[0].velocity.y() - vy) < bound);
      // While it has had every detection, the filter's own velocity variance is the steady state
      // worked out independently (a gated-out detection widens it for a few cycles).
      if (out.tracks[0].hits == out.tracks[0].age + 1) {
        CHECK(std::sqrt(out.tracks[0].covariance(2, 2)) == Approx(sigma_v).epsilon(0.01));
        ++steady_checks;
      }
    }
  }
  CHECK(steady_checks > 500);
}

namespace {

struct RobotPath {
  double speed_mps;
  double yaw_rate_rps;
  Pose2 at(double t) const {
    if (yaw_rate_rps == 0.0) return {speed_mps * t, 0.0, 0.0};
    const double r = speed_mps / yaw_rate_rps, yaw = yaw_rate_rps * t;
    return {r * std::sin(yaw), r * (1.0 - std::cos(yaw)), yaw};
  }
};

// A person standing at `world` seen from the robot's pose.
Eigen::Vector2d seen_from(const Pose2& pose, const Eigen::Vector2d& world) {
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  const Eigen::Vector2d d = world - Eigen::Vector2d(pose.x_m, pose.y_m);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

}  // namespace

TEST_CASE("tracker: with odometry a standing person passed by a turning robot stands still",
          "[tracking][tracker]") {
  const TrackerParams p = default_params();
  const double bound = 3.0 * steady_state_velocity_sigma(p, kPeriodS);
  const RobotPath robot{0.5, 0.3};  // 0.5 m/s on a 1.67 m radius to the left
  const Eigen::Vector2d person(4.0, 3.0);
  Tracker tracker(p);
  Noise noise(5, p.measurement_noise_m);
  for (int cycle = 0; cycle < 300; ++cycle) {
    const Pose2 pose = robot.at(cycle * kPeriodS);
    const Eigen::Vector2d seen = seen_from(pose, person);
    std::optional<Odometry> motion;
    if (cycle > 0) motion = relative_motion(robot.at((cycle - 1) * kPeriodS), pose);
    const std::vector<Detection> d{noise.at(seen.x(), seen.y())};
    const TrackerOutput& out = tracker.update(cycle * kPeriodNs, d, motion);
    if (cycle < 200) continue;
    INFO("cycle " << cycle);
    REQUIRE(out.tracks.size() == 1);
    REQUIRE(out.tracks[0].id == 1);
    CHECK(std::abs(out.tracks[0].velocity.x()) < bound);
    CHECK(std::abs(out.tracks[0].velocity.y()) < bound);
    CHECK((out.tracks[0].position - seen).norm() < 3.0 * p.measurement_noise_m);
  }
}

TEST_CASE("tracker: without odometry a standing person moves against the robot's motion",
          "[tracking][tracker]") {
  const TrackerParams p = default_params();
  const double sigma_v = steady_state_velocity_sigma(p, kPeriodS);
  const Eigen::Vector2d person(8.0, 3.0);
  SECTION("driving straight: the velocity is minus the robot's") {
    const RobotPath robot{0.7, 0.0};
    Tracker tracker(p);
    Noise noise(6, p.measurement_noise_m);
    for (int cycle = 0; cycle < 300; ++cycle) {
      const Eigen::Vector2d seen = seen_from(robot.at(cycle * kPeriodS), person);
      const TrackerOutput& out =
          tracker.update(cycle * kPeriodNs, std::vector<Detection>{noise.at(seen.x(), seen.y())});
      if (cycle < 200) continue;
      REQUIRE(out.tracks.size() == 1);
      CHECK(std::abs(out.tracks[0].velocity.x() - (-0.7)) < 3.0 * sigma_v);
      CHECK(std::abs(out.tracks[0].velocity.y()) < 3.0 * sigma_v);
    }
  }
  SECTION("turning on the spot: the velocity is minus omega x position") {
    const RobotPath robot{0.0, 0.2};
    Tracker tracker(p);
    Noise noise(8, p.measurement_noise_m);
    for (int cycle = 0; cycle < 300; ++cycle) {
      const Pose2 pose{0.0, 0.0, robot.yaw_rate_rps * cycle * kPeriodS};
      const Eigen::Vector2d seen = seen_from(pose, person);
      const TrackerOutput& out =
          tracker.update(cycle * kPeriodNs, std::vector<Detection>{noise.at(seen.x(), seen.y())});
      if (cycle < 200) continue;
      // Seen from a frame turning at omega, a fixed point moves at -omega x p = omega (p_y, -p_x); the
      // 0.34 m/s^2 centripetal term adds a lag far below sigma_v.
      const Eigen::Vector2d expected(robot.yaw_rate_rps * seen.y(), -robot.yaw_rate_rps * seen.x());
      REQUIRE(out.tracks.size() == 1);
      CHECK(std::abs(out.tracks[0].velocity.x() - expected.x()) < 3.0 * sigma_v);
      CHECK(std::abs(out.tracks[0].velocity.y() - expected.y()) < 3.0 * sigma_v);
    }
  }
}

TEST_CASE("tracker: irregular intervals and missing scans still give the right velocity",
          "[tracking][tracker]") {
  const TrackerParams p = default_params();
  // The slowest rate the scans come at bounds the velocity's uncertainty from above.
  const double bound = 3.0 * steady_state_velocity_sigma(p, 0.1);
  Tracker tracker(p);
  Noise noise(21, p.measurement_noise_m);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<std::int64_t> gap_ns(5'000'000, 100'000'000);  // 5..100 ms
  const double vx = 0.6, vy = 0.9;
  std::int64_t stamp = 1'765'700'000'000'000'000;  // a CLOCK_REALTIME value
  const std::int64_t start = stamp;
  for (int cycle = 0; cycle < 300; ++cycle) {
    stamp += gap_ns(rng);
    const double t = static_cast<double>(stamp - start) * 1e-9;
    const TrackerOutput& out =
        tracker.update(stamp, std::vector<Detection>{noise.at(1.0 + vx * t, -4.0 + vy * t)});
    if (cycle < 150) continue;
    REQUIRE(out.tracks.size() == 1);
    REQUIRE(out.tracks[0].id == 1);
    CHECK(std::abs(out.tracks[0].velocity.x() - vx) < bound);
    CHECK(std::abs(out.tracks[0].velocity.y() - vy) < bound);
  }
}

TEST_CASE("tracker: a stamp not after the last is an error and changes nothing", "[tracking][tracker]") {
  Tracker tracker(default_params());
  Tracker twin(default_params());
  const std::vector<Detection> one{{4.0, 1.0, 0.8}};
  for (int cycle = 1; cycle <= 4; ++cycle) {
    tracker.update(cycle * kPeriodNs, one);
    twin.update(cycle * kPeriodNs, one);
  }
  const std::vector<Detection> elsewhere{{9.0, -3.0, 0.8}};
  CHECK_THROWS_WITH(tracker.update(4 * kPeriodNs, elsewhere),
                    Catch::Contains("is not after the previous one"));
  CHECK_THROWS_AS(tracker.update(2 * kPeriodNs, elsewhere), std::invalid_argument);
  const std::vector<Detection> moved{{4.02, 1.01, 0.8}};
  const TrackerOutput& a = tracker.update(5 * kPeriodNs, moved);
  const TrackerOutput& b = twin.update(5 * kPeriodNs, moved);
  CHECK(a.detections[0].track_id == b.detections[0].track_id);
  CHECK(a.tracks[0].position == b.tracks[0].position);
  CHECK(a.tracks[0].covariance == b.tracks[0].covariance);
  CHECK(tracker.track_count() == 1);
}

TEST_CASE("tracker: bad detections and odometry are errors naming them", "[tracking][tracker]") {
  Tracker tracker(default_params());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(tracker.update(0, std::vector<Detection>{{1.0, 1.0, 0.5}, {nan, 1.0, 0.5}}),
                    Catch::Contains("detection 1 has a non-finite position"));
  CHECK_THROWS_WITH(tracker.update(0, std::vector<Detection>{{1.0, 1.0, 1.5}}),
                    Catch::Contains("detection 0 has probability"));
  CHECK_THROWS_WITH(tracker.update(0, std::vector<Detection>{},
                                   Odometry{0.0, std::numeric_limits<double>::infinity(), 0.0}),
                    Catch::Contains("odometry"));
  CHECK(tracker.track_count() == 0);
  CHECK_NOTHROW(tracker.update(0, std::vector<Detection>{{1.0, 1.0, 0.5}}));
}

TEST_CASE("tracker: bad parameters are errors naming the parameter", "[tracking][tracker]") {
  TrackerParams p = default_params();
  p.gate_distance_m = 0.0;
  CHECK_THROWS_WITH(Tracker(p), Catch::Contains("gate_distance"));
  p = default_params();
  p.confirm_hits = 0;
  CHECK_THROWS_WITH(Tracker(p), Catch::Contains("confirm_hits"));
  p = default_params();
  p.delete_misses = -1;
  CHECK_THROWS_WITH(Tracker(p), Catch::Contains("delete_misses"));
  p = default_params();
  p.process_noise_mps2 = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(Tracker(p), Catch::Contains("process_noise"));
  p = default_params();
  p.measurement_noise_m = -0.1;
  CHECK_THROWS_WITH(Tracker(p), Catch::Contains("measurement_noise"));
  p = default_params();
  p.gate_probability = 1.0;
  CHECK_THROWS_WITH(Tracker(p), Catch::Contains("gate_probability"));
}

TEST_CASE("tracker: the configuration's settings are the tracker's parameters", "[tracking][tracker]") {
  config::TrackingSettings s;
  s.gate_distance = 1.7;
  s.confirm_hits = 4;
  s.delete_misses = 9;
  s.process_noise = 0.5;
  s.measurement_noise = 0.03;
  const TrackerParams p = wiring::tracker_params(s);
  CHECK(p.gate_distance_m == 1.7);
  CHECK(p.confirm_hits == 4);
  CHECK(p.delete_misses == 9);
  CHECK(p.process_noise_mps2 == 0.5);
  CHECK(p.measurement_noise_m == 0.03);
  CHECK(gate_threshold(p) == Approx(13.8155).epsilon(1e-4));  // chi-square, 2 dof, 99.9%
  TrackerParams p99 = p;
  p99.gate_probability = 0.99;
  CHECK(gate_threshold(p99) == Approx(9.2103).epsilon(1e-4));
}

TEST_CASE("tracker: the Euclidean gate holds after a long gap, when the Mahalanobis one would not",
          "[tracking][tracker]") {
  const TrackerParams p = default_params();  // gate 1.0 m
  const std::vector<Detection> here{{5.0, 0.0, 0.8}};
  const auto confirmed_tracker = [&] {
    Tracker t(p);
    for (int cycle = 0; cycle < 10; ++cycle) t.update(cycle * kPeriodNs, here);
    return t;
  };
  // 2 s without a scan: the predicted position spreads over metres, so any nearby detection passes the
  // chi-square test; only the 1 m gate decides.
  const std::int64_t later = 9 * kPeriodNs + 2'000'000'000;
  Tracker near = confirmed_tracker();
  CHECK(near.update(later, std::vector<Detection>{{5.9, 0.0, 0.8}}).detections[0].track_id == 1);
  Tracker far = confirmed_tracker();
  const TrackerOutput& out = far.update(later, std::vector<Detection>{{6.1, 0.0, 0.8}});
  CHECK_FALSE(out.detections[0].tracked());
  REQUIRE(out.tracks.size() == 1);
  CHECK(out.tracks[0].misses == 1);
  CHECK(far.track_count() == 2);  // the old one coasting, a tentative one at the new place
}

TEST_CASE("tracker: the Mahalanobis gate rejects a jump a settled track cannot make", "[tracking][tracker]") {
  const TrackerParams p = default_params();
  Tracker tracker(p);
  const std::vector<Detection> here{{5.0, 0.0, 0.8}};
  for (int cycle = 0; cycle < 100; ++cycle) tracker.update(cycle * kPeriodNs, here);
  // Settled on a standing target, the predicted position variance is below R, so S < 2 R = 0.02 m^2
  // and a 0.6 m jump (inside the 1 m gate) has d^2 > 0.36 / 0.02 = 18 > 13.8.
  REQUIRE(tracker.output().tracks[0].covariance(0, 0) < p.measurement_noise_m * p.measurement_noise_m);
  const TrackerOutput& out = tracker.update(100 * kPeriodNs, std::vector<Detection>{{5.6, 0.0, 0.8}});
  CHECK_FALSE(out.detections[0].tracked());
  CHECK(out.tracks[0].misses == 1);
}

TEST_CASE("tracker: a huge gap between stamps gives finite estimates, never NaN", "[tracking][tracker]") {
  Tracker tracker(default_params());
  const std::vector<Detection> here{{5.0, 0.0, 0.8}};
  tracker.update(std::numeric_limits<std::int64_t>::min(), here);
  tracker.update(std::numeric_limits<std::int64_t>::min() + kPeriodNs, here);
  tracker.update(std::numeric_limits<std::int64_t>::min() + 2 * kPeriodNs, here);
  const TrackerOutput& out = tracker.update(std::numeric_limits<std::int64_t>::max(), here);
  REQUIRE(out.tracks.size() == 1);
  CHECK(out.tracks[0].position.allFinite());
  CHECK(out.tracks[0].velocity.allFinite());
  CHECK(out.tracks[0].covariance.allFinite());
}

TEST_CASE("tracker: reset forgets the tracks and the stamp but never reuses an id", "[tracking][tracker]") {
  Tracker tracker(default_params());
  const std::vector<Detection> one{{4.0, 1.0, 0.8}};
  for (int cycle = 10; cycle < 13; ++cycle) tracker.update(cycle * kPeriodNs, one);
  CHECK(tracker.output().detections[0].track_id == 1);
  tracker.reset();
  CHECK(tracker.track_count() == 0);
  for (int cycle = 0; cycle < 3; ++cycle)
    tracker.update(cycle * kPeriodNs, one);  // earlier stamps: allowed now
  CHECK(tracker.output().detections[0].track_id == 2);
}
