// Overlapped cycles on replay: the detection half of consecutive cycles (the laser module, then
// the camera stage on the paired frame) runs on worker threads, while the pipeline thread commits
// the finished cycles in scan order (fusion, hysteresis, alarm confirmation, the sink's tracking
// and datagrams).
//
// Why: a replay is bound by throughput, not latency, and one cycle at a time leaves a core idle
// whenever the cycle's work cannot be split (the laser stage, a frame with one cluster in view,
// the datagram), so two cores were used 1.15 times on average (docs/benchmarks.md). With whole
// cycles handed to workers, each worker is busy from one cycle to the next.
//
// Why the output stays the same: what a worker computes depends on its cycle's scan and frame
// only (the laser module's detections on the scan, the camera stage's P_camera on the frame's
// pixels and the clusters), and every worker has stages of its own. Everything that carries
// history from one cycle to the next runs at the commit, on the pipeline thread, in scan order.
// So the datagrams are those of the cycles run one after the other, however the threads are
// scheduled (two replays differ in `sent_ns` only).
//
// Bounded: at most `depth` cycles are in flight; the pipeline thread hands out the next one only
// when a slot is free, and the slots' storage is kept from cycle to cycle.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ugvwatch/common/wakeup.hpp"
#include "ugvwatch/frame.hpp"
#include "ugvwatch/laser/laser_detector.hpp"
#include "ugvwatch/pipeline/cycle.hpp"
#include "ugvwatch/scan.hpp"

namespace ugvwatch::pipeline {

// One cycle in flight: its inputs, copied in by the pipeline thread, and what its worker found.
struct CycleSlot {
  Scan scan;
  Frame frame;
  bool has_frame = false;

  std::vector<laser::LaserDetection> detections;
  std::vector<std::optional<double>> p_camera;  // one per detection
  std::vector<CameraRegion> regions;            // the camera stage's, when it ran
  bool camera_ran = false;
  std::optional<std::string> cycle_error;   // the laser stage failed: the cycle is lost
  std::optional<std::string> vision_error;  // the camera stage failed: the cycle is laser-only
};

class CycleWorkers {
 public:
  // `threads` workers, `depth` slots (at least one per worker); `finished` is notified whenever
  // a cycle is done. Frames are preallocated at `frame_bytes`.
  CycleWorkers(std::size_t threads, std::size_t depth, std::size_t frame_bytes, common::Wakeup& finished);
  ~CycleWorkers();
  CycleWorkers(const CycleWorkers&) = delete;
  CycleWorkers& operator=(const CycleWorkers&) = delete;

  // Gives every worker stages of its own, copies of these; only while idle(). False (and nothing
  // changed) when `camera` cannot be copied (CameraStage::clone()).
  bool set_stages(const laser::LaserDetector& laser, const CameraStage* camera);

  // Pipeline thread. The slot to fill for the next cycle, nullptr while all are in flight; then
  // submit() hands it to the workers.
  [[nodiscard]] CycleSlot* free_slot();
  void submit();
  // Pipeline thread. The oldest cycle in flight if its worker is done with it, else nullptr (so
  // cycles come out in the order they went in); release_head() frees its slot.
  [[nodiscard]] CycleSlot* finished_head();
  void release_head();
  // Nothing in flight.
  [[nodiscard]] bool idle() const;

 private:
  enum class State : std::uint8_t { free, queued, running, done };
  struct Stages {
    std::unique_ptr<laser::LaserDetector> laser;
    std::unique_ptr<CameraStage> camera;
  };

  void work(std::size_t worker);
  // The detection half of one cycle; every failure is kept in the slot, none leaves.
  static void detect(Stages& stages, CycleSlot& slot) noexcept;

  common::Wakeup& finished_;
  std::vector<std::unique_ptr<CycleSlot>> slots_;
  std::vector<State> states_;  // guarded by mutex_
  std::size_t head_ = 0;       // oldest slot in flight (pipeline thread)
  std::size_t tail_ = 0;       // next slot to fill (pipeline thread)
  std::size_t in_flight_ = 0;  // guarded by mutex_
  std::size_t next_take_ = 0;  // oldest queued slot, taken next by a worker; guarded by mutex_
  std::size_t queued_ = 0;     // guarded by mutex_
  std::vector<Stages> stages_;  // one per worker; replaced only while idle
  mutable std::mutex mutex_;
  std::condition_variable work_cv_;
  bool stopping_ = false;  // guarded by mutex_
  std::vector<std::thread> threads_;
};

}  // namespace ugvwatch::pipeline
