#include "ugvwatch/tracking/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ugvwatch::tracking {

Tracker::Tracker(const TrackerParams& params) : params_(params), gate_threshold_(0.0) {
  validate(params_);
  gate_threshold_ = gate_threshold(params_);
}

void Tracker::reset() {
  tracks_.clear();
  last_stamp_ns_.reset();
  output_.detections.clear();
  output_.tracks.clear();
}

const TrackerOutput& Tracker::update(std::int64_t stamp_ns, std::span<const Detection> detections,
                                     const std::optional<Odometry>& motion) {
  check(stamp_ns, detections, motion);
  predict(stamp_ns, motion);
  associate(detections);
  correct_and_manage(detections);
  start_tracks(detections);
  report();
  return output_;
}

void Tracker::check(std::int64_t stamp_ns, std::span<const Detection> detections,
                    const std::optional<Odometry>& motion) const {
  if (last_stamp_ns_ && stamp_ns <= *last_stamp_ns_) {
    throw std::invalid_argument("tracker: scan stamp " + std::to_string(stamp_ns) +
                                " ns is not after the previous one, " + std::to_string(*last_stamp_ns_) +
                                " ns");
  }
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const Detection& d = detections[i];
    if (!std::isfinite(d.x_m) || !std::isfinite(d.y_m)) {
      throw std::invalid_argument("tracker: detection " + std::to_string(i) + " has a non-finite position (" +
                                  std::to_string(d.x_m) + ", " + std::to_string(d.y_m) + ")");
    }
    if (!(d.probability >= 0.0 && d.probability <= 1.0)) {
      throw std::invalid_argument("tracker: detection " + std::to_string(i) + " has probability " +
                                  std::to_string(d.probability) + ", outside [0, 1]");
    }
  }
  if (motion &&
      !(std::isfinite(motion->dx_m) && std::isfinite(motion->dy_m) && std::isfinite(motion->dyaw_rad))) {
    throw std::invalid_argument("tracker: odometry (" + std::to_string(motion->dx_m) + ", " +
                                std::to_string(motion->dy_m) + ", " + std::to_string(motion->dyaw_rad) +
                                ") is not finite");
  }
}

void Tracker::predict(std::int64_t stamp_ns, const std::optional<Odometry>& motion) {
  if (last_stamp_ns_) {
    // The difference of two int64 taken as unsigned is exact even across the whole int64 range.
    const auto elapsed_ns =
        static_cast<std::uint64_t>(stamp_ns) - static_cast<std::uint64_t>(*last_stamp_ns_);
    const double dt_s = static_cast<double>(elapsed_ns) * 1e-9;
    for (Track& track : tracks_) {
      if (motion) track.filter.move_frame(*motion);
      track.filter.predict(dt_s, params_.process_noise_mps2);
      ++track.age;
    }
  }
  last_stamp_ns_ = stamp_ns;
}

void Tracker::associate(std::span<const Detection> detections) {
  const std::size_t rows = tracks_.size();
  const std::size_t cols = detections.size();
  cost_.assign(rows * cols, kForbidden);
  innovations_.resize(rows * cols);
  const double gate_distance_squared = params_.gate_distance_m * params_.gate_distance_m;
  for (std::size_t t = 0; t < rows; ++t) {
    for (std::size_t d = 0; d < cols; ++d) {
      const Eigen::Vector2d z(detections[d].x_m, detections[d].y_m);
      Innovation& innovation = innovations_[t * cols + d];
      innovation = tracks_[t].filter.innovation(z, params_.measurement_noise_m);
      if (innovation.mahalanobis_squared > gate_threshold_) continue;
      if (innovation.residual.squaredNorm() > gate_distance_squared) continue;
      // The negative log-likelihood of the pair (up to a constant): a track that has coasted, with a
      // wide covariance, does not win a detection merely because its Mahalanobis distance is small.
      cost_[t * cols + d] = innovation.mahalanobis_squared + innovation.log_det_covariance;
    }
  }
  solver_.solve(cost_, rows, cols, track_to_detection_);
}

void Tracker::correct_and_manage(std::span<const Detection> detections) {
  const std::size_t cols = detections.size();
  output_.detections.assign(cols, DetectionTrack{});
  detection_taken_.assign(cols, 0);
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    Track& track = tracks_[t];
    const int d = track_to_detection_[t];
    if (d == kUnassigned) {
      ++track.misses;
      track.consecutive_hits = 0;
      continue;
    }
    const auto column = static_cast<std::size_t>(d);
    detection_taken_[column] = 1;
    track.filter.update(innovations_[t * cols + column], params_.measurement_noise_m);
    ++track.hits;
    ++track.consecutive_hits;
    track.misses = 0;
    track.probability = detections[column].probability;
    if (track.consecutive_hits >= params_.confirm_hits) track.confirmed = true;
    if (track.confirmed) {
      const Eigen::Vector2d v = track.filter.velocity();
      output_.detections[column] = {track.id, v.x(), v.y()};
    }
  }
  // A tentative track goes at its first miss; a confirmed one after delete_misses in a row.
  std::erase_if(tracks_, [&](const Track& track) {
    return track.misses > 0 && (!track.confirmed || track.misses >= params_.delete_misses);
  });
}

void Tracker::start_tracks(std::span<const Detection> detections) {
  for (std::size_t d = 0; d < detections.size(); ++d) {
    if (detection_taken_[d]) continue;
    const Detection& detection = detections[d];
    Track track{next_id_++,
                ConstantVelocityFilter(Eigen::Vector2d(detection.x_m, detection.y_m),
                                       params_.measurement_noise_m, params_.initial_speed_sigma_mps)};
    track.probability = detection.probability;
    track.confirmed = params_.confirm_hits <= 1;
    if (track.confirmed) output_.detections[d] = {track.id, 0.0, 0.0};
    tracks_.push_back(std::move(track));
  }
}

void Tracker::report() {
  output_.tracks.clear();
  for (const Track& track : tracks_) {
    if (!track.confirmed) continue;
    TrackReport& r = output_.tracks.emplace_back();
    r.id = track.id;
    r.position = track.filter.position();
    r.velocity = track.filter.velocity();
    r.covariance = track.filter.covariance();
    r.age = track.age;
    r.hits = track.hits;
    r.misses = track.misses;
    r.probability = track.probability;
  }
}

}  // namespace ugvwatch::tracking
