#include "ugvwatch/pipeline/pipeline.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/fusion/fusion.hpp"

namespace ugvwatch::pipeline {

namespace {
constexpr auto kIdleWait = std::chrono::milliseconds(100);
constexpr std::int64_t kSheddingReportNs = 1'000'000'000;
constexpr std::size_t kReplayLookahead = 4;
// A UTM-30LX-EW's full scan; other scanners' fewer steps fit, more grow the storage once.
constexpr std::size_t kScanSteps = 1081;

// Preallocates every slot's buffers, so that no copy into the queue allocates after start.
template <typename T, typename Prepare>
void prepare_slots(common::SpscPoolQueue<T>& queue, Prepare prepare) {
  std::vector<T*> taken;
  while (T* slot = queue.try_acquire()) {
    prepare(*slot);
    taken.push_back(slot);
  }
  for (T* slot : taken) queue.release(slot);
}
// On replay the settling rule that guesses the next frame's stamp is off (see SyncOptions).
SyncOptions replay_sync(const PipelineOptions& options) {
  SyncOptions sync = options.sync;
  if (options.timing == Timing::replay) sync.settle_by_frame_interval = false;
  return sync;
}

}  // namespace

Pipeline::Pipeline(PipelineOptions options, std::unique_ptr<laser::LaserDetector> laser,
                   std::unique_ptr<CameraStage> camera, CycleSink& sink)
    : options_(options),
      laser_(std::move(laser)),
      camera_(std::move(camera)),
      sink_(sink),
      scans_(options.scan_queue, &wakeup_),
      frames_(options.frame_queue, &wakeup_),
      sync_(replay_sync(options)),
      laser_hysteresis_(options.laser_hysteresis),
      alarm_confirmation_(options.alarm_confirmation),
      latencies_ms_(kLatencyWindow, 0.0) {
  score_laser_ = [this] { score_laser_alongside(); };
  prepare_slots(scans_, [](Scan& s) {
    s.ranges_mm.reserve(kScanSteps);
    s.intensities.reserve(kScanSteps);
  });
  const auto frame_bytes = static_cast<std::size_t>(options.frame_width) * static_cast<std::size_t>(options.frame_height);
  prepare_slots(frames_, [&](Frame& f) { f.pixels.reserve(frame_bytes); });
  // The synchronizer gives each slot other storage back for the scan it takes: for as many scans
  // as it can ever hold at once (every queued one), ready now.
  sync_.preallocate_scans(options.scan_queue, kScanSteps);
  std::fill(latencies_ms_.begin(), latencies_ms_.end(), std::nan(""));
}

Pipeline::~Pipeline() { stop(); }

void Pipeline::start() {
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void Pipeline::stop() {
  if (!thread_.joinable()) return;
  if (options_.timing == Timing::replay) end_of_input();
  running_ = false;
  wakeup_.notify();
  thread_.join();
}

bool Pipeline::offer_scan(const Scan& scan) {
  ++scans_in_;
  Scan* slot = scans_.try_acquire();
  while (slot == nullptr && options_.timing == Timing::replay && running_) {
    if (thread_done_) break;  // a pipeline thread that died takes nothing any more
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    slot = scans_.try_acquire();
  }
  if (slot == nullptr) {
    ++scans_dropped_;
    return false;
  }
  *slot = scan;  // copy-assignment reuses the slot's reserved storage
  scans_.publish(slot);
  return true;
}

bool Pipeline::offer_frame(const Frame& frame) {
  ++frames_in_;
  Frame* slot = frames_.try_acquire();
  // On replay, once the pipeline has processed every scan no frame is needed any more: the camera
  // stream's tail (a recording may hold frames past its last scan) is left out, not waited for, and
  // not counted as lost, so that the replay's heartbeats do not depend on when the reader stopped.
  while (slot == nullptr && options_.timing == Timing::replay && running_) {
    if (thread_done_) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    slot = frames_.try_acquire();
  }
  if (slot == nullptr) {
    ++frames_dropped_;
    return false;
  }
  *slot = frame;
  frames_.publish(slot);
  return true;
}

void Pipeline::set_camera_live(bool live) {
  camera_live_ = live;
  wakeup_.notify();
}

void Pipeline::end_of_input() {
  input_ended_ = true;
  // Live there is nothing to wait for any more. On replay the camera stream ends by itself
  // (set_camera_live(false) from its reader): its frames still pair with the last scans.
  if (options_.timing == Timing::live) camera_live_ = false;
  wakeup_.notify();
}

std::int64_t Pipeline::now_ns() const {
  if (options_.timing == Timing::live) return realtime_ns();
  // On replay, time is what the data says: only as far as every stream that goes on has reached.
  constexpr auto end_of_time = std::numeric_limits<std::int64_t>::max() / 2;
  const auto scan_time = input_ended_ ? end_of_time : replay_scan_time_;
  return frames_to_come_ ? std::min(scan_time, replay_frame_time_) : scan_time;
}

void Pipeline::drain(std::int64_t& now) {
  // Frames first: a scan and its frame that arrived together must meet. On replay, frames wait in
  // the queue rather than overflow the synchronizer's buffer, so none is ever dropped there.
  const bool replay = options_.timing == Timing::replay;
  while (!replay || sync_.buffered_frames() + 1 < options_.sync.max_frames) {
    Frame* f = frames_.try_pop();
    if (f == nullptr) break;
    if (options_.timing == Timing::replay) {
      replay_frame_time_ = std::max(replay_frame_time_, f->received_ns != 0 ? f->received_ns : f->host_ns);
    }
    sync_.push_frame(*f);
    frames_.release(f);
  }
  // Likewise scans: on replay the queue is the back-pressure (the reader waits for room), instead
  // of scans piling up in the synchronizer.
  while ((!replay || sync_.waiting_scans() < kReplayLookahead)) {
    Scan* s = scans_.try_pop();
    if (s == nullptr) break;
    const auto arrived = options_.timing == Timing::replay ? s->received_ns : realtime_ns();
    if (options_.timing == Timing::replay) replay_scan_time_ = std::max(replay_scan_time_, s->received_ns);
    sync_.push_scan(*s, arrived);
    scans_.release(s);
  }
  // On replay the camera's end is a point in its stream: the frames it offered before it ended
  // still pair with their scans, however far its reader ran ahead of this thread.
  frames_to_come_ = camera_ != nullptr && (camera_live_.load() || (replay && frames_.backlog() > 0));
  sync_.set_camera_live(frames_to_come_);
  now = now_ns();
}

void Pipeline::shed() {
  if (options_.timing == Timing::replay || sync_.waiting_scans() <= 1) return;
  last_shed_mono_ns_ = monotonic_ns();
  switch (options_.shed_policy) {
    case ShedPolicy::drop_oldest:
      while (sync_.waiting_scans() > 1) {
        sync_.release_head();  // unprocessed: shed
        ++scans_shed_;
      }
      break;
    case ShedPolicy::drop_newest:
      while (sync_.waiting_scans() > 1) {
        sync_.drop_tail();
        ++scans_shed_;
      }
      break;
    case ShedPolicy::laser_only:
      backlog_left_ = std::max(backlog_left_, sync_.waiting_scans() - 1);
      break;
  }
}

void Pipeline::update_between_cycles(StageUpdate update) {
  {
    std::lock_guard lock(update_mutex_);
    if (!pending_update_) {
      pending_update_ = std::move(update);
    } else {
      // Merged into the one still waiting: what the later one sets wins; both `also`s run, in order.
      auto& p = *pending_update_;
      if (update.decision) p.decision = update.decision;
      if (update.laser) p.laser = std::move(update.laser);
      if (update.replace_camera) {
        p.replace_camera = true;
        p.camera = std::move(update.camera);
      }
      if (update.also) {
        p.also = p.also ? [first = std::move(p.also), second = std::move(update.also)] {
          first();
          second();
        }
                        : std::move(update.also);
      }
    }
    update_pending_ = true;
  }
  wakeup_.notify();
}

void Pipeline::apply_pending_update() {
  if (!update_pending_.load()) return;
  std::optional<StageUpdate> update;
  {
    std::lock_guard lock(update_mutex_);
    update.swap(pending_update_);
  }
  if (update) {
    if (update->decision) {
      options_.fusion_rule = update->decision->fusion_rule;
      options_.threshold = update->decision->threshold;
      options_.laser_threshold = update->decision->laser_threshold;
      options_.zone = update->decision->zone;
      if (update->decision->laser_hysteresis != options_.laser_hysteresis) {
        options_.laser_hysteresis = update->decision->laser_hysteresis;
        laser_hysteresis_ = HumanHysteresis(options_.laser_hysteresis);
        laser_hysteresis_.reserve(seen_humans_.capacity());
      }
      // New confirmation rules start from an empty history: the old one was counted by other rules.
      if (update->decision->alarm_confirmation != options_.alarm_confirmation) {
        options_.alarm_confirmation = update->decision->alarm_confirmation;
        alarm_confirmation_ = AlarmConfirmation(options_.alarm_confirmation);
        alarm_confirmation_.reserve(seen_humans_.capacity());
      }
    }
    if (update->laser) std::swap(laser_, update->laser);
    if (update->replace_camera) std::swap(camera_, update->camera);
    if (update->also) {
      try {
        update->also();
      } catch (const std::exception& e) {
        spdlog::error("pipeline update failed: {}", e.what());
      }
    }
    // The replaced stages are freed by the owner's thread (release_replaced()).
    std::lock_guard lock(update_mutex_);
    if (update->laser) replaced_lasers_.push_back(std::move(update->laser));
    if (update->camera) replaced_cameras_.push_back(std::move(update->camera));
  }
  std::lock_guard lock(update_mutex_);
  update_pending_ = pending_update_.has_value();
}

void Pipeline::release_replaced() {
  std::vector<std::unique_ptr<laser::LaserDetector>> lasers;
  std::vector<std::unique_ptr<CameraStage>> cameras;
  {
    std::lock_guard lock(update_mutex_);
    lasers.swap(replaced_lasers_);
    cameras.swap(replaced_cameras_);
  }
}

void Pipeline::run() {
  // The last boundary: a cycle's failure is caught in loop() already, so only the pipeline's own
  // machinery can get here. The thread then ends as if the input had; the loop counter stops, so
  // systemd's watchdog restarts the daemon (docs/reliability.md).
  try {
    loop();
  } catch (const std::exception& e) {
    spdlog::critical("pipeline thread failed: {}", e.what());
  } catch (...) {
    spdlog::critical("pipeline thread failed: unknown exception");
  }
  {
    // Set under the mutex that wait_until_idle() waits with, so its wake-up is not lost.
    std::lock_guard lock(idle_mutex_);
    thread_done_ = true;
  }
  idle_cv_.notify_all();
}

void Pipeline::loop() {
  std::int64_t now = now_ns();
  for (;;) {
    auto wait = std::chrono::duration_cast<std::chrono::microseconds>(kIdleWait);
    if (const auto deadline = sync_.deadline_ns(); deadline && options_.timing == Timing::live) {
      const auto until = std::chrono::microseconds(std::max<std::int64_t>(0, (*deadline - now) / 1000 + 1));
      wait = std::min(wait, until);
    }
    wakeup_.wait_for(wait);
    ++loop_ticks_;
    apply_pending_update();
    // Read before draining: every offer made before end_of_input() is then in this drain.
    const bool ended = input_ended_.load();
    drain(now);
    shed();
    while (const auto pair = sync_.ready(now)) {
      apply_pending_update();
      if (before_cycle_) before_cycle_();
      const bool skip_vision = backlog_left_ > 0;
      if (backlog_left_ > 0) --backlog_left_;
      // A cycle that fails is lost, counted and logged; the next scan is processed as usual.
      try {
        process(*pair->scan, pair->frame, skip_vision);
      } catch (const std::exception& e) {
        if (cycle_errors_++ % 100 == 0) spdlog::error("cycle of scan {} failed: {}", pair->scan->seq, e.what());
      } catch (...) {
        if (cycle_errors_++ % 100 == 0) spdlog::error("cycle of scan {} failed: unknown exception", pair->scan->seq);
      }
      sync_.release_head();
      drain(now);
      shed();
    }
    {
      std::lock_guard lock(idle_mutex_);
      idle_cv_.notify_all();
    }
    if (!running_ && options_.timing == Timing::live) break;
    if (ended && sync_.waiting_scans() == 0) break;
  }
}

void Pipeline::run_camera_stage(const Scan& scan, const Frame& frame) {
  scored_scan_ = &scan;
  laser_scored_ = false;
  laser_error_ = nullptr;
  // The camera stage's boundary: a failure there leaves this cycle laser-only (every P_camera
  // absent), counted in vision_errors and kept for the heartbeat's camera_reason.
  std::string what;
  try {
    camera_->classify_alongside(frame, detections_, p_camera_, score_laser_);
  } catch (const std::exception& e) {
    what = e.what();
  } catch (...) {
    what = "unknown exception";
  }
  scored_scan_ = nullptr;
  if (!what.empty()) {
    p_camera_.assign(detections_.size(), std::nullopt);
    if (vision_errors_++ % 100 == 0) spdlog::error("camera stage failed, cycle run laser-only: {}", what);
    std::lock_guard lock(error_mutex_);
    last_vision_error_ = std::move(what);
  }
  // A stage that broke its word and never ran the laser's half leaves it to this thread.
  if (!laser_scored_) laser_->classify(scan, detections_);
  // The laser's failure is the cycle's, as when the camera is off; a camera failure of the same
  // cycle is counted above all the same.
  if (laser_error_) std::rethrow_exception(std::exchange(laser_error_, nullptr));
}

void Pipeline::score_laser_alongside() {
  laser_scored_ = true;
  try {
    laser_->classify(*scored_scan_, detections_);
  } catch (...) {
    laser_error_ = std::current_exception();
  }
}

std::string Pipeline::last_vision_error() const {
  std::lock_guard lock(error_mutex_);
  return last_vision_error_;
}

void Pipeline::process(const Scan& scan, const Frame* frame, bool skip_vision) {
  const bool camera_runs = frame != nullptr && camera_ != nullptr && !skip_vision;
  // The clusters first; their scoring runs beside the camera stage when it runs (docs/design.md,
  // "A cycle on two cores").
  laser_->segment(scan, detections_);
  // As much room as the detector made for the most clusters a scan can have: no cycle allocates.
  if (p_camera_.capacity() < detections_.capacity()) p_camera_.reserve(detections_.capacity());
  if (result_.clusters.capacity() < detections_.capacity()) result_.clusters.reserve(detections_.capacity());
  if (seen_humans_.capacity() < detections_.capacity()) {
    seen_humans_.reserve(detections_.capacity());
    alarm_confirmation_.reserve(detections_.capacity());
    laser_hysteresis_.reserve(detections_.capacity());
  }
  p_camera_.assign(detections_.size(), std::nullopt);
  result_.had_frame = frame != nullptr;
  result_.vision_skipped = skip_vision && frame != nullptr && camera_ != nullptr;
  if (camera_runs) {
    run_camera_stage(scan, *frame);
  } else {
    laser_->classify(scan, detections_);
  }
  if (result_.vision_skipped) ++vision_shed_;
  if (frame != nullptr) ++paired_;

  result_.scan_seq = scan.seq;
  result_.stamp_ns = scan.host_ns;
  result_.received_ns = scan.received_ns;
  result_.clusters.resize(detections_.size());
  seen_humans_.clear();
  laser_hysteresis_.begin_scan(scan.host_ns);
  for (std::size_t i = 0; i < detections_.size(); ++i) {
    const auto& d = detections_[i];
    auto& c = result_.clusters[i];
    c.index = i;
    c.x = d.cluster.centroid.x;
    c.y = d.cluster.centroid.y;
    c.range_m = d.cluster.range_m;
    c.bearing_rad = d.cluster.bearing_rad;
    c.p_laser = d.probability;
    c.p_camera = p_camera_[i];
    c.p = fusion::fuse(options_.fusion_rule, c.p_laser, c.p_camera);
    // Judged by the laser alone, a cluster meets the laser's own operating point (laser_model.threshold,
    // measured on held-out real scans; docs/evaluation.md), not the fusion's; near a human of the
    // last laser_model.keep_seconds, the lower keep_threshold (docs/laser.md, "Keeping a person").
    if (c.p_camera) {
      c.human = c.p >= options_.threshold;
    } else {
      c.human = c.p >= options_.laser_threshold ||
                (c.p >= options_.laser_hysteresis.keep_threshold && laser_hysteresis_.near_recent(c.x, c.y));
    }
    c.in_zone = options_.zone.contains(c.x, c.y);
    if (c.human) seen_humans_.push_back({c.x, c.y, c.in_zone});
  }
  laser_hysteresis_.end_scan(seen_humans_);
  result_.alarm = alarm_confirmation_.update(seen_humans_);
  result_.scan = &scan;
  result_.frame = frame;
  result_.detections = detections_;
  result_.regions = camera_runs ? camera_->regions() : std::span<const CameraRegion>{};
  if (result_.regions.size() != detections_.size()) result_.regions = {};
  sink_.on_cycle(result_);
  result_.scan = nullptr;
  result_.frame = nullptr;
  result_.detections = {};
  result_.regions = {};
  ++cycles_;
  if (options_.timing == Timing::live) record_latency(realtime_ns() - scan.received_ns);
}

void Pipeline::record_latency(std::int64_t ns) {
  std::lock_guard lock(latency_mutex_);
  latencies_ms_[latency_next_] = static_cast<double>(ns) / 1e6;
  latency_next_ = (latency_next_ + 1) % kLatencyWindow;
}

PipelineStats Pipeline::stats() const {
  PipelineStats s;
  s.scans_in = scans_in_;
  s.frames_in = frames_in_;
  s.scans_dropped = scans_dropped_;
  s.frames_dropped = frames_dropped_;
  s.scans_shed = scans_shed_;
  s.vision_shed = vision_shed_;
  s.cycles = cycles_;
  s.loop_ticks = loop_ticks_;
  s.paired = paired_;
  s.vision_errors = vision_errors_;
  s.cycle_errors = cycle_errors_;
  const auto last_shed = last_shed_mono_ns_.load();
  s.shedding = last_shed != 0 && monotonic_ns() - last_shed < kSheddingReportNs;
  // On the stack, and partially ordered rather than sorted: stats() runs on every tick of the
  // main thread and must not allocate (docs/design.md, "Memory").
  std::array<double, kLatencyWindow> window;
  std::size_t n = 0;
  {
    std::lock_guard lock(latency_mutex_);
    for (const double v : latencies_ms_) {
      if (!std::isnan(v)) window[n++] = v;
    }
  }
  if (n > 0) {
    const auto at = [&](double q) {
      const auto k = std::min(n - 1, static_cast<std::size_t>(q * static_cast<double>(n)));
      std::nth_element(window.begin(), window.begin() + static_cast<std::ptrdiff_t>(k),
                       window.begin() + static_cast<std::ptrdiff_t>(n));
      return window[k];
    };
    s.latency_ms_p50 = at(0.50);
    s.latency_ms_p99 = at(0.99);
  }
  return s;
}

void Pipeline::wait_until_idle() const {
  std::unique_lock lock(idle_mutex_);
  idle_cv_.wait(lock, [&] {
    const auto done = cycles_.load() + cycle_errors_.load() + scans_shed_.load() + scans_dropped_.load();
    return done >= scans_in_.load() || thread_done_.load();
  });
}

}  // namespace ugvwatch::pipeline
