// The processing pipeline: sensor data in (from driver threads or a replay), cycles out.
//
//   driver threads ──(lock-free SPSC pools, never block)──► pipeline thread
//                                                            ├─ synchronizer (scan ↔ frame)
//                                                            ├─ laser module → clusters, P_laser
//                                                            ├─ camera stage → P_camera
//                                                            ├─ fusion → P, human, alarm
//                                                            └─ sink (tracking, datagrams)
//
// Load: if the driver queue is full (the pipeline thread is stuck) the newest item is dropped at
// the driver and counted. If processing falls behind, so that more than one scan waits after a
// cycle, the shed policy decides: drop_oldest (skip the oldest waiting scans, keep the newest),
// drop_newest (finish the backlog in order, skip what arrives meanwhile), or laser_only (keep every
// scan, skip the camera stage until the backlog is gone). Either way no backlog builds up, and
// the heartbeat says so. On replay nothing is shed and producers wait for room instead, so the
// same recording always gives the same cycles.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ugvwatch/common/sensor_state.hpp"
#include "ugvwatch/common/spsc_pool_queue.hpp"
#include "ugvwatch/frame.hpp"
#include "ugvwatch/fusion/fusion_rule.hpp"
#include "ugvwatch/laser/laser_detector.hpp"
#include "ugvwatch/pipeline/alarm_confirmation.hpp"
#include "ugvwatch/pipeline/alarm_zone.hpp"
#include "ugvwatch/pipeline/cycle.hpp"
#include "ugvwatch/pipeline/human_hysteresis.hpp"
#include "ugvwatch/pipeline/scan_frame_synchronizer.hpp"
#include "ugvwatch/pipeline/shed_policy.hpp"
#include "ugvwatch/scan.hpp"

namespace ugvwatch::pipeline {

enum class Timing {
  live,    // time is CLOCK_REALTIME; shedding on
  replay,  // time is the recorded time of the data; no shedding; producers wait for room
};

struct PipelineOptions {
  Timing timing = Timing::live;
  std::size_t scan_queue = 64;
  std::size_t frame_queue = 8;
  SyncOptions sync;
  ShedPolicy shed_policy = ShedPolicy::drop_oldest;
  fusion::FusionRule fusion_rule = fusion::FusionRule::mean;
  double threshold = 0.5;        // fused P at or above: human (a cluster the camera judged)
  double laser_threshold = 0.5;  // P_laser at or above: human (a cluster the camera did not judge)
  HysteresisOptions laser_hysteresis;  // the laser-judged cluster near a recent human: a lower bar
  AlarmZone zone;
  AlarmConfirmationOptions alarm_confirmation;  // default: every human in the zone alarms at once
  int frame_width = 752;   // frames are preallocated at this size
  int frame_height = 480;
};

// How a cycle's clusters are judged; a reload changes it between two cycles.
struct DecisionSettings {
  fusion::FusionRule fusion_rule = fusion::FusionRule::mean;
  double threshold = 0.5;
  double laser_threshold = 0.5;
  HysteresisOptions laser_hysteresis;
  AlarmZone zone;
  AlarmConfirmationOptions alarm_confirmation;
};

// What a reload changes in a running pipeline. Its thread applies all of it at once, between two
// cycles, so that no cycle sees half of it; whatever is left unset stays as it is.
struct StageUpdate {
  std::optional<DecisionSettings> decision;
  std::unique_ptr<laser::LaserDetector> laser;  // null: keep the running one
  bool replace_camera = false;                  // true: `camera` replaces the running stage
  std::unique_ptr<CameraStage> camera;          // null with replace_camera: no camera stage
  // Runs on the pipeline thread in the same pause, after the rest (the sink's own settings).
  std::function<void()> also;
};

struct PipelineStats {
  std::uint64_t scans_in = 0;          // offered by the laser side
  std::uint64_t frames_in = 0;
  std::uint64_t scans_dropped = 0;     // queue full at the driver
  std::uint64_t frames_dropped = 0;
  std::uint64_t scans_shed = 0;        // skipped by the shed policy
  std::uint64_t vision_shed = 0;       // cycles run laser-only by the shed policy
  std::uint64_t cycles = 0;            // scans fully processed
  std::uint64_t loop_ticks = 0;        // pipeline thread iterations (progress, for the watchdog)
  std::uint64_t paired = 0;            // cycles with a frame
  std::uint64_t vision_errors = 0;     // cycles the camera stage failed in (run laser-only instead)
  std::uint64_t cycle_errors = 0;      // cycles that failed outside the camera stage (no datagram)
  bool shedding = false;               // a shed happened in the last second
  double latency_ms_p50 = 0;           // scan received → cycle done, over the last 10 s
  double latency_ms_p99 = 0;
};

class Pipeline {
 public:
  Pipeline(PipelineOptions options, std::unique_ptr<laser::LaserDetector> laser,
           std::unique_ptr<CameraStage> camera, CycleSink& sink);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  void start();
  // Finishes what is queued (on replay) or drops it (live), then joins the pipeline thread.
  void stop();

  // Producer side; each from one thread only (the laser's and the camera's). Live: never blocks,
  // returns false when the item had to be dropped. Replay: waits for room.
  bool offer_scan(const Scan& scan);
  bool offer_frame(const Frame& frame);
  // Live: whether frames can be expected (camera ok). Replay: whether the camera stream goes on.
  void set_camera_live(bool live);
  // Replay: no more data will come; everything queued is processed.
  void end_of_input();

  [[nodiscard]] PipelineStats stats() const;
  // What the camera stage's last failure said ("" if it never failed).
  [[nodiscard]] std::string last_vision_error() const;
  // Hands `update` to the pipeline thread, which applies it before its next cycle; returns at once.
  // A later update given before that replaces the parts of this one it sets.
  void update_between_cycles(StageUpdate update);
  // Whether an update is still waiting for the pipeline thread.
  [[nodiscard]] bool update_pending() const { return update_pending_.load(); }
  // Frees the stages that updates replaced. Not on the pipeline thread: a camera stage joins its
  // workers when it goes. Called by the owner between two of its own ticks.
  void release_replaced();

  // Blocks until every offered scan was processed or shed (replay and tests).
  void wait_until_idle() const;

  // Test hook: runs on the pipeline thread before each cycle (to stall it on purpose).
  void set_before_cycle_hook(std::function<void()> hook) { before_cycle_ = std::move(hook); }

 private:
  // The pipeline thread: loop() inside a boundary that no exception passes (docs/reliability.md).
  void run();
  void loop();
  void drain(std::int64_t& now_ns);
  void shed();
  void process(const Scan& scan, const Frame* frame, bool skip_vision);
  // Runs the camera stage with the laser's scoring of the cycle beside it; returns with both done.
  void run_camera_stage(const Scan& scan, const Frame& frame);
  void score_laser_alongside();
  void apply_pending_update();
  std::int64_t now_ns() const;
  void record_latency(std::int64_t ns);

  PipelineOptions options_;
  std::unique_ptr<laser::LaserDetector> laser_;
  std::unique_ptr<CameraStage> camera_;
  CycleSink& sink_;

  common::Wakeup wakeup_;
  common::SpscPoolQueue<Scan> scans_;
  common::SpscPoolQueue<Frame> frames_;
  ScanFrameSynchronizer sync_;

  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> camera_live_{false};
  std::atomic<bool> input_ended_{false};
  std::atomic<bool> thread_done_{false};  // the pipeline thread has returned; set under idle_mutex_
  bool frames_to_come_ = false;           // pipeline thread only: frames may still come (drain())

  // Replay time frontier: the latest recorded arrival per stream.
  std::int64_t replay_scan_time_ = 0;
  std::int64_t replay_frame_time_ = 0;

  std::vector<laser::LaserDetection> detections_;
  std::vector<std::optional<double>> p_camera_;
  CycleResult result_;
  HumanHysteresis laser_hysteresis_;
  AlarmConfirmation alarm_confirmation_;
  std::vector<SeenHuman> seen_humans_;  // this cycle's humans, for the hysteresis and the confirmation
  std::size_t backlog_left_ = 0;  // laser_only / drop_newest: scans of the current backlog
  std::function<void()> before_cycle_;
  // The laser's half of a cycle, as the camera stage runs it beside its own (made once: no
  // allocation per cycle), and what it leaves for process().
  std::function<void()> score_laser_;
  const Scan* scored_scan_ = nullptr;
  bool laser_scored_ = false;
  std::exception_ptr laser_error_;

  mutable std::mutex update_mutex_;
  std::optional<StageUpdate> pending_update_;  // guarded by update_mutex_
  std::atomic<bool> update_pending_{false};
  std::vector<std::unique_ptr<laser::LaserDetector>> replaced_lasers_;  // guarded by update_mutex_
  std::vector<std::unique_ptr<CameraStage>> replaced_cameras_;          // guarded by update_mutex_

  std::atomic<std::uint64_t> scans_in_{0}, frames_in_{0}, scans_dropped_{0}, frames_dropped_{0}, scans_shed_{0},
      vision_shed_{0}, cycles_{0}, loop_ticks_{0}, paired_{0}, vision_errors_{0}, cycle_errors_{0};
  mutable std::mutex error_mutex_;
  std::string last_vision_error_;  // guarded by error_mutex_
  std::atomic<std::int64_t> last_shed_mono_ns_{0};

  mutable std::mutex latency_mutex_;
  std::vector<double> latencies_ms_;  // ring of the last kLatencyWindow cycles
  std::size_t latency_next_ = 0;
  static constexpr std::size_t kLatencyWindow = 400;  // 10 s at 40 Hz

  mutable std::mutex idle_mutex_;
  mutable std::condition_variable idle_cv_;
};

}  // namespace ugvwatch::pipeline
