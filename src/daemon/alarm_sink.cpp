#include "alarm_sink.hpp"

#include <cmath>
#include <numbers>

#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/wiring/tracking_options.hpp"

namespace ugvwatch::daemon {

AlarmSink::AlarmSink(const config::Config& config, output::AlarmPublisher& publisher, std::mutex& publisher_mutex)
    : send_empty_(config.alarm.send_empty),
      fusion_name_(config::to_string(config.fusion.rule)),
      publisher_(publisher),
      publisher_mutex_(publisher_mutex) {
  message_.fusion = fusion_name_;
  message_.humans.reserve(64);
  make_tracker(config);
}

void AlarmSink::make_tracker(const config::Config& config) {
  tracker_.reset();
  last_tracked_ns_.reset();
  if (config.tracking.enabled) {
    tracker_.emplace(wiring::tracker_params(config.tracking));
    tracked_humans_.reserve(64);
  }
}

void AlarmSink::apply(const config::Config& config, bool restart_tracking) {
  send_empty_ = config.alarm.send_empty;
  fusion_name_ = config::to_string(config.fusion.rule);
  message_.fusion = fusion_name_;
  if (restart_tracking) make_tracker(config);
}

void AlarmSink::track(std::int64_t stamp_ns) {
  if (tracked_humans_.capacity() < message_.humans.capacity()) tracked_humans_.reserve(message_.humans.capacity());
  tracked_humans_.clear();
  for (const auto& h : message_.humans) tracked_humans_.push_back({h.x, h.y, h.p});
  // The motion since the previous scan, from odometry at most half a second old.
  std::optional<tracking::Odometry> motion;
  if (odometry_ != nullptr && last_tracked_ns_ && stamp_ns > *last_tracked_ns_) {
    if (const auto sample = odometry_->latest(realtime_ns(), 500'000'000)) {
      motion = tracking::motion_from_velocity(sample->speed_mps, sample->yaw_rate_rps,
                                              static_cast<double>(stamp_ns - *last_tracked_ns_) / 1e9);
    }
  }
  last_tracked_ns_ = stamp_ns;
  const tracking::TrackerOutput* out = nullptr;
  try {
    out = &tracker_->update(stamp_ns, tracked_humans_, motion);
  } catch (const std::invalid_argument& e) {
    // A scan stamped at or before the last one (a clock step, a replay that starts over): the
    // tracks cannot be carried back in time, so they start afresh from this scan.
    spdlog::warn("tracking: {}; starting the tracks afresh", e.what());
    tracker_->reset();
    try {
      out = &tracker_->update(stamp_ns, tracked_humans_);
    } catch (const std::invalid_argument& again) {
      spdlog::error("tracking: {}; this cycle is reported untracked", again.what());
      return;
    }
  }
  for (std::size_t i = 0; i < message_.humans.size(); ++i) {
    const auto& t = out->detections[i];
    if (!t.tracked()) continue;
    message_.humans[i].id = t.track_id;
    message_.humans[i].vx = t.vx_mps;
    message_.humans[i].vy = t.vy_mps;
  }
}

void AlarmSink::set_replay_heartbeat(std::int64_t interval_ns, ReplayHeartbeat fill) {
  heartbeat_interval_ns_ = interval_ns;
  replay_heartbeat_ = std::move(fill);
}

void AlarmSink::on_cycle(const pipeline::CycleResult& result) {
  if (replay_heartbeat_) {
    if (next_heartbeat_ns_ == 0) next_heartbeat_ns_ = result.stamp_ns + heartbeat_interval_ns_;
    while (result.stamp_ns >= next_heartbeat_ns_) {
      replay_heartbeat_(next_heartbeat_ns_, heartbeat_);
      std::lock_guard lock(publisher_mutex_);
      if (publisher_.publish(heartbeat_).ok()) ++datagrams_;
      next_heartbeat_ns_ += heartbeat_interval_ns_;
    }
  }

  // Room for every cluster the pipeline can report, made once: no cycle allocates.
  if (message_.humans.capacity() < result.clusters.capacity()) message_.humans.reserve(result.clusters.capacity());
  message_.humans.clear();
  for (const auto& c : result.clusters) {
    if (!c.human) continue;
    output::HumanReport h;
    h.id = c.index;
    h.x = c.x;
    h.y = c.y;
    h.range = c.range_m;
    h.bearing_deg = c.bearing_rad * 180.0 / std::numbers::pi;
    h.p_laser = c.p_laser;
    h.p_camera = c.p_camera;
    h.p = c.p;
    h.in_camera = c.p_camera.has_value();
    message_.humans.push_back(h);
  }
  if (tracker_) track(result.stamp_ns);
  message_.stamp_ns = result.stamp_ns;
  message_.alarm = result.alarm;
  std::optional<std::uint64_t> datagram_seq;
  if (!message_.humans.empty() || send_empty_) {
    std::lock_guard lock(publisher_mutex_);
    const auto seq_before = publisher_.next_seq();
    const auto sent = publisher_.publish(message_);
    if (publisher_.next_seq() != seq_before) datagram_seq = message_.seq;
    if (sent.ok()) {
      ++datagrams_;
    } else if (not_sent_log_.admit(monotonic_ns())) {
      // Once per cycle while it lasts: rate-limited (docs/reliability.md, "Logs").
      spdlog::error("detection datagram not sent: {}{}", sent.error().message, not_sent_log_.note());
    }
  }
  if (observer_) observer_({result, message_, datagram_seq, tracker_.has_value()});
}

}  // namespace ugvwatch::daemon
