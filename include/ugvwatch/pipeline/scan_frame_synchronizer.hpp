// Pairs each laser scan with the camera frame nearest to it in time.
//
// Waiting policy, per scan and in scan order (scans are never reordered):
//   - The scan's partner is the buffered frame whose exposure stamp is nearest to the scan's stamp,
//     if it lies within `tolerance` (default: half a frame period).
//   - A scan is released as soon as its partner is settled, i.e. no frame still to come can be
//     nearer: frames come in stamp order, so that is the case once a frame stamped at or after the
//     scan has arrived, or once the newest frame is so close before the scan that even the next
//     one, due no sooner than the shortest of the recent frame intervals, would be farther. It is
//     also released at once when the camera is not live (off, down, stale, or its recording ended).
//   - Otherwise the scan waits, but never longer than `max_wait` after it arrived; then it is
//     released with the best frame so far, or alone (laser only).
//   - Frames too old to pair with any waiting or future scan are discarded; at most `max_frames`
//     are buffered (the oldest is dropped first).
// Time is passed in, never read from a clock: live, it is CLOCK_REALTIME; on replay, the recorded
// time of the event being replayed, so a replay pairs exactly as the live run did.
#pragma once

#include <array>
#include <cstdint>
#include <boost/circular_buffer.hpp>
#include <optional>
#include <vector>

#include "ugvwatch/frame.hpp"
#include "ugvwatch/scan.hpp"

namespace ugvwatch::pipeline {

struct SyncOptions {
  std::int64_t tolerance_ns = 8'333'333;  // half a 60 Hz frame period
  std::int64_t max_wait_ns = 20'000'000;
  std::size_t max_frames = 8;
  // Settle a scan before a frame after it has come when the next frame, a frame interval on, could
  // not be nearer (live: saves waiting). Off on replay, where the next frame is only a read away:
  // a camera's stamps jitter, so an interval shorter than all recent ones may follow, and a replay
  // must not depend on how far its reader ran ahead.
  bool settle_by_frame_interval = true;
};

struct SyncCounters {
  std::uint64_t paired = 0;          // scans released with a frame
  std::uint64_t laser_only = 0;      // scans released without one
  std::uint64_t waited_out = 0;      // of those, released because max_wait ran out
  std::uint64_t frames_unused = 0;   // frames discarded without being paired
  std::uint64_t frames_overflow = 0; // of those, dropped because the buffer was full
};

class ScanFrameSynchronizer {
 public:
  explicit ScanFrameSynchronizer(SyncOptions options);

  // Storage for `scans` waiting scans of `steps` readings, made now: the storage push_scan hands
  // back then already has room for a whole scan, however deep a backlog is met first after start
  // (a first use would otherwise allocate there, on a cycle: docs/design.md, "Memory"). Frames are
  // not made ahead: at a camera's full size they would double the frame queue's memory.
  void preallocate_scans(std::size_t scans, std::size_t steps);

  // Takes the contents of `scan` (swapped out; `scan` gets recycled storage back).
  void push_scan(Scan& scan, std::int64_t now_ns);
  // Takes the contents of `frame` likewise. Frames must come in stamp order.
  void push_frame(Frame& frame);
  void set_camera_live(bool live) { camera_live_ = live; }

  struct Pair {
    Scan* scan;
    const Frame* frame;  // nullptr: laser only
  };
  // The oldest scan if its pairing is settled at `now_ns`. It stays valid until release_head().
  [[nodiscard]] std::optional<Pair> ready(std::int64_t now_ns);
  // Done with the oldest scan, processed (the one ready() returned) or not (load shedding):
  // recycles it and discards frames nobody can use any more.
  void release_head();
  // Drops the newest waiting scan unprocessed (load shedding); a scan alone is also the oldest.
  void drop_tail();

  // When the oldest scan's wait runs out; nullopt when no scan waits.
  [[nodiscard]] std::optional<std::int64_t> deadline_ns() const;
  [[nodiscard]] std::size_t waiting_scans() const { return scans_.size(); }
  [[nodiscard]] std::size_t buffered_frames() const { return frames_.size(); }
  [[nodiscard]] const SyncCounters& counters() const { return counters_; }

 private:
  struct Waiting {
    Scan scan;
    std::int64_t arrived_ns;
  };

  struct Buffered {
    Frame frame;
    bool used;
  };

  void discard_old_frames();
  Buffered* nearest_frame(std::int64_t stamp_ns);
  [[nodiscard]] bool settled(std::int64_t stamp_ns) const;
  [[nodiscard]] std::optional<std::int64_t> shortest_frame_interval() const;

  // Stamp differences of the last frames: how soon the next frame can come at the earliest.
  static constexpr std::size_t kIntervals = 8;
  std::array<std::int64_t, kIntervals> intervals_{};
  std::size_t interval_count_ = 0;
  std::optional<std::int64_t> last_frame_ns_;

  SyncOptions options_;
  bool camera_live_ = false;
  // Rings, not deques: a deque frees and allocates blocks as it goes round, at every few scans.
  // They grow (doubling) only past the most that ever waited, so the laser path stops allocating
  // after warm-up (docs/design.md, "Memory").
  boost::circular_buffer<Waiting> scans_;
  boost::circular_buffer<Buffered> frames_;
  std::vector<Scan> spare_scans_;
  std::vector<Frame> spare_frames_;
  const Frame* head_frame_ = nullptr;
  SyncCounters counters_;
};

}  // namespace ugvwatch::pipeline
