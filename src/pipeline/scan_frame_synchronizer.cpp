#include "ugvwatch/pipeline/scan_frame_synchronizer.hpp"

#include <algorithm>
#include <cstdlib>
#include <utility>

namespace ugvwatch::pipeline {

namespace {
template <typename Ring>
void make_room(Ring& ring) {
  if (ring.full()) ring.set_capacity(std::max<std::size_t>(8, 2 * ring.capacity()));
}
}  // namespace

ScanFrameSynchronizer::ScanFrameSynchronizer(SyncOptions options)
    : options_(options), scans_(16), frames_(std::max<std::size_t>(options.max_frames, 1)) {}

void ScanFrameSynchronizer::preallocate_scans(std::size_t scans, std::size_t steps) {
  if (scans_.capacity() < scans + 1) scans_.set_capacity(scans + 1);
  spare_scans_.reserve(scans + 1);
  while (spare_scans_.size() < scans) {
    Scan& spare = spare_scans_.emplace_back();
    spare.ranges_mm.reserve(steps);
    spare.intensities.reserve(steps);
  }
}

void ScanFrameSynchronizer::push_scan(Scan& scan, std::int64_t now_ns) {
  Scan storage;
  if (!spare_scans_.empty()) {
    storage = std::move(spare_scans_.back());
    spare_scans_.pop_back();
  }
  std::swap(storage, scan);
  make_room(scans_);
  scans_.push_back({std::move(storage), now_ns});
}

void ScanFrameSynchronizer::push_frame(Frame& frame) {
  if (last_frame_ns_ && frame.host_ns > *last_frame_ns_) {
    intervals_[interval_count_ % kIntervals] = frame.host_ns - *last_frame_ns_;
    ++interval_count_;
  }
  last_frame_ns_ = frame.host_ns;
  if (frames_.size() >= options_.max_frames) {
    if (!frames_.front().used) ++counters_.frames_unused;
    spare_frames_.push_back(std::move(frames_.front().frame));
    frames_.pop_front();
    ++counters_.frames_overflow;
  }
  Frame storage;
  if (!spare_frames_.empty()) {
    storage = std::move(spare_frames_.back());
    spare_frames_.pop_back();
  }
  std::swap(storage, frame);
  make_room(frames_);
  frames_.push_back({std::move(storage), false});
  discard_old_frames();
}

ScanFrameSynchronizer::Buffered* ScanFrameSynchronizer::nearest_frame(std::int64_t stamp_ns) {
  Buffered* best = nullptr;
  std::int64_t best_gap = options_.tolerance_ns + 1;
  for (auto& f : frames_) {
    const auto gap = std::llabs(f.frame.host_ns - stamp_ns);
    if (gap < best_gap) {
      best_gap = gap;
      best = &f;
    }
  }
  return best;
}

std::optional<std::int64_t> ScanFrameSynchronizer::shortest_frame_interval() const {
  if (interval_count_ == 0) return std::nullopt;
  const auto n = std::min(interval_count_, kIntervals);
  return *std::min_element(intervals_.begin(), intervals_.begin() + static_cast<std::ptrdiff_t>(n));
}

bool ScanFrameSynchronizer::settled(std::int64_t stamp) const {
  if (frames_.empty()) return false;
  const auto newest = frames_.back().frame.host_ns;
  if (newest >= stamp) return true;
  // The next frame comes at newest + interval or later; it cannot be nearer than the newest when
  // newest + interval - stamp >= stamp - newest.
  if (!options_.settle_by_frame_interval) return false;
  const auto interval = shortest_frame_interval();
  return interval && 2 * (stamp - newest) <= *interval;
}

std::optional<ScanFrameSynchronizer::Pair> ScanFrameSynchronizer::ready(std::int64_t now_ns) {
  if (scans_.empty()) return std::nullopt;
  auto& head = scans_.front();
  const auto stamp = head.scan.host_ns;
  const bool settled_by_frame = settled(stamp);
  const bool waited_out = now_ns - head.arrived_ns >= options_.max_wait_ns;
  if (camera_live_ && !settled_by_frame && !waited_out) return std::nullopt;

  Buffered* partner = nearest_frame(stamp);
  head_frame_ = partner != nullptr ? &partner->frame : nullptr;
  if (partner != nullptr) {
    partner->used = true;
    ++counters_.paired;
  } else {
    ++counters_.laser_only;
    if (camera_live_ && !settled_by_frame) ++counters_.waited_out;
  }
  return Pair{&head.scan, head_frame_};
}

void ScanFrameSynchronizer::release_head() {
  if (scans_.empty()) return;
  spare_scans_.push_back(std::move(scans_.front().scan));
  scans_.pop_front();
  head_frame_ = nullptr;
  discard_old_frames();
}

void ScanFrameSynchronizer::drop_tail() {
  if (scans_.size() <= 1) return release_head();
  spare_scans_.push_back(std::move(scans_.back().scan));
  scans_.pop_back();
}

void ScanFrameSynchronizer::discard_old_frames() {
  // A frame older than (oldest waiting scan - tolerance) can pair with nothing any more: scans
  // only get later. Without waiting scans, the newest frame is kept for the next scan.
  while (!frames_.empty()) {
    const auto& oldest = frames_.front();
    // Without waiting scans nothing is discarded here: the next scan (stamped at its start, it
    // arrives a scan period later) still needs recent frames; max_frames bounds the buffer.
    if (scans_.empty() || oldest.frame.host_ns >= scans_.front().scan.host_ns - options_.tolerance_ns) break;
    if (!oldest.used) ++counters_.frames_unused;
    spare_frames_.push_back(std::move(frames_.front().frame));
    frames_.pop_front();
  }
}

std::optional<std::int64_t> ScanFrameSynchronizer::deadline_ns() const {
  if (scans_.empty()) return std::nullopt;
  return scans_.front().arrived_ns + options_.max_wait_ns;
}

}  // namespace ugvwatch::pipeline
