// Multi-person tracker on the laser's (or the fusion's) detected humans: a constant-velocity Kalman
// filter per person, Mahalanobis and Euclidean gating, global-nearest-neighbour association solved
// optimally, and track confirmation and deletion by consecutive hits and misses. docs/tracking.md
// gives the model, the rules and the frame conventions.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "ugvwatch/tracking/assignment_solver.hpp"
#include "ugvwatch/tracking/constant_velocity_filter.hpp"
#include "ugvwatch/tracking/odometry.hpp"
#include "ugvwatch/tracking/tracker_params.hpp"

namespace ugvwatch::tracking {

// A human detected in this scan, in the laser frame (REP-103, metres).
struct Detection {
  double x_m = 0.0;
  double y_m = 0.0;
  double probability = 1.0;  // the fused probability p (the caller passes only p >= its threshold)
};

// Track ids start at 1; 0 means "no confirmed track".
inline constexpr std::uint64_t kNoTrack = 0;

// What the tracker says about one input detection.
struct DetectionTrack {
  std::uint64_t track_id = kNoTrack;  // the confirmed track it updated, or kNoTrack
  double vx_mps = 0.0;                // that track's velocity after the update (0 without a track)
  double vy_mps = 0.0;
  [[nodiscard]] bool tracked() const { return track_id != kNoTrack; }
};

// A confirmed track, for diagnostics.
struct TrackReport {
  std::uint64_t id = kNoTrack;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();    // m, laser frame of this scan
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();    // m/s, laser axes of this scan
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();  // of (x, y, vx, vy)
  int age = 0;               // updates since the track started (0 in the update that started it)
  int hits = 0;              // updates in which it had a detection, the first one included
  int misses = 0;            // consecutive updates without a detection up to this one (0: detected now)
  double probability = 0.0;  // of the last detection it had
};

struct TrackerOutput {
  std::vector<DetectionTrack> detections;  // one per input detection, in the same order
  std::vector<TrackReport> tracks;         // every confirmed track, by ascending id
};

class Tracker {
 public:
  // Throws std::invalid_argument (see validate(TrackerParams)).
  explicit Tracker(const TrackerParams& params);

  // One scan: predicts every track to stamp_ns, associates the detections and manages the tracks.
  // `motion` is the robot's motion since the previous update (odometry.hpp); with it, tracks are
  // carried into this scan's laser frame first and velocities are over ground, without it they
  // are relative to the robot. The returned reference stays valid until the next update or reset.
  // Throws std::invalid_argument, leaving the tracker as it was, when stamp_ns is not after the
  // previous update's, a detection's coordinates are not finite, its probability lies outside
  // [0, 1], or the motion is not finite.
  const TrackerOutput& update(std::int64_t stamp_ns, std::span<const Detection> detections,
                              const std::optional<Odometry>& motion = std::nullopt);

  // Forgets every track and the last stamp (after a clock step backwards or a restarted replay).
  // Ids keep counting: none is ever given twice by one Tracker.
  void reset();

  [[nodiscard]] const TrackerParams& params() const { return params_; }
  [[nodiscard]] const TrackerOutput& output() const { return output_; }
  // Tentative and confirmed tracks alive after the last update.
  [[nodiscard]] std::size_t track_count() const { return tracks_.size(); }

 private:
  struct Track {
    std::uint64_t id;
    ConstantVelocityFilter filter;
    bool confirmed = false;
    int age = 0;
    int hits = 1;
    int consecutive_hits = 1;
    int misses = 0;
    double probability = 0.0;
  };

  void check(std::int64_t stamp_ns, std::span<const Detection> detections,
             const std::optional<Odometry>& motion) const;
  void predict(std::int64_t stamp_ns, const std::optional<Odometry>& motion);
  void associate(std::span<const Detection> detections);
  void correct_and_manage(std::span<const Detection> detections);
  void start_tracks(std::span<const Detection> detections);
  void report();

  TrackerParams params_;
  double gate_threshold_;
  std::uint64_t next_id_ = 1;
  std::optional<std::int64_t> last_stamp_ns_;
  std::vector<Track> tracks_;
  AssignmentSolver solver_;
  std::vector<double> cost_;
  std::vector<Innovation> innovations_;  // tracks x detections, row-major, for the pairs that pass the gate
  std::vector<int> track_to_detection_;
  std::vector<char> detection_taken_;
  TrackerOutput output_;
};

}  // namespace ugvwatch::tracking
