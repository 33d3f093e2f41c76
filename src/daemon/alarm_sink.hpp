// Turns each processed cycle into a detection datagram (docs/alarms.md) and, on replay, also
// emits the heartbeat on recorded time, so that a replay's datagram sequence is reproducible.
// With tracking on, the humans of each cycle go through the tracker first: a human on a confirmed
// track carries the track's id and velocity; one not (yet) on a confirmed track keeps its cluster
// index and has no velocity, so that no human is ever held back from an alarm.
#pragma once

#include <functional>
#include <mutex>
#include <optional>
#include <vector>

#include "odometry_input.hpp"
#include "ugvwatch/common/repeat_limiter.hpp"
#include "ugvwatch/config/config.hpp"
#include "ugvwatch/daemon/cycle_observer.hpp"
#include "ugvwatch/output/alarm_publisher.hpp"
#include "ugvwatch/pipeline/cycle.hpp"
#include "ugvwatch/tracking/tracker.hpp"

namespace ugvwatch::daemon {

class AlarmSink final : public pipeline::CycleSink {
 public:
  using ReplayHeartbeat = std::function<void(std::int64_t recorded_ns, output::HeartbeatMessage&)>;

  AlarmSink(const config::Config& config, output::AlarmPublisher& publisher, std::mutex& publisher_mutex);

  void on_cycle(const pipeline::CycleResult& result) override;

  // A reload's settings, on the pipeline thread between two cycles (Pipeline::update_between_cycles).
  // `restart_tracking`: the tracking settings changed, so the tracks start afresh under the new ones.
  void apply(const config::Config& config, bool restart_tracking);

  // On replay: called on the pipeline thread once per `interval_ns` of recorded time, to fill the
  // heartbeat it then sends.
  void set_replay_heartbeat(std::int64_t interval_ns, ReplayHeartbeat fill);

  [[nodiscard]] std::uint64_t datagrams() const { return datagrams_; }

  // Shown every cycle after its datagram; set before the pipeline starts.
  void set_observer(CycleObserver observer) { observer_ = std::move(observer); }

  // Live, with tracking.odometry set: the robot's motion between scans comes from there, so that
  // velocities are over ground. `odometry` must outlive the sink.
  void set_odometry(const OdometryInput* odometry) { odometry_ = odometry; }

 private:
  void track(std::int64_t stamp_ns);
  void make_tracker(const config::Config& config);

  bool send_empty_;
  std::string fusion_name_;
  output::AlarmPublisher& publisher_;
  std::mutex& publisher_mutex_;
  output::DetectionMessage message_;
  ReplayHeartbeat replay_heartbeat_;
  std::int64_t heartbeat_interval_ns_ = 0;
  std::int64_t next_heartbeat_ns_ = 0;
  output::HeartbeatMessage heartbeat_;
  std::uint64_t datagrams_ = 0;
  RepeatLimiter not_sent_log_;
  std::optional<tracking::Tracker> tracker_;
  std::vector<tracking::Detection> tracked_humans_;
  const OdometryInput* odometry_ = nullptr;
  std::optional<std::int64_t> last_tracked_ns_;
  CycleObserver observer_;
};

}  // namespace ugvwatch::daemon
