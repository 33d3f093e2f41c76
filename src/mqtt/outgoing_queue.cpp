#include "ugvwatch/mqtt/outgoing_queue.hpp"

#include <algorithm>

#include "ugvwatch/output/alarm_types.hpp"

namespace ugvwatch::mqtt {

OutgoingQueue::Room::Room(std::size_t capacity) : slots(std::max<std::size_t>(capacity, 1)), order(slots.size()) {
  for (auto& slot : slots) slot.reserve(output::max_datagram_bytes);
}

bool OutgoingQueue::Room::push(std::string_view payload, std::uint64_t number) {
  bool dropped = false;
  if (count == slots.size()) {
    head = (head + 1) % slots.size();
    --count;
    dropped = true;
  }
  const auto tail = (head + count) % slots.size();
  slots[tail].assign(payload.substr(0, output::max_datagram_bytes));
  order[tail] = number;
  ++count;
  return dropped;
}

void OutgoingQueue::Room::pop_into(std::string& out) {
  // The slot gets `out`'s storage in exchange: as large as a datagram, so that the producer's
  // next copy into it does not allocate.
  if (out.capacity() < output::max_datagram_bytes) out.reserve(output::max_datagram_bytes);
  out.swap(slots[head]);
  head = (head + 1) % slots.size();
  --count;
}

OutgoingQueue::OutgoingQueue(std::size_t detection_capacity, std::size_t heartbeat_capacity)
    : detections_(detection_capacity), heartbeats_(heartbeat_capacity) {}

void OutgoingQueue::push(output::DocumentKind kind, std::string_view payload) {
  {
    std::lock_guard lock(mutex_);
    const auto number = counters_.pushed++;
    if (kind == output::DocumentKind::detection) {
      if (detections_.push(payload, number)) ++counters_.dropped_detections;
    } else {
      if (heartbeats_.push(payload, number)) ++counters_.dropped_heartbeats;
    }
  }
  ready_.notify_one();
}

bool OutgoingQueue::pop(QueuedDocument& out, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!ready_.wait_for(lock, timeout,
                       [this] { return closed_ || detections_.count > 0 || heartbeats_.count > 0; }))
    return false;
  if (closed_) return false;
  // The older of the two heads: documents leave in the order they came.
  const bool detection = heartbeats_.count == 0 || (detections_.count > 0 && detections_.oldest() < heartbeats_.oldest());
  out.kind = detection ? output::DocumentKind::detection : output::DocumentKind::heartbeat;
  (detection ? detections_ : heartbeats_).pop_into(out.payload);
  return true;
}

void OutgoingQueue::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
}

QueueCounters OutgoingQueue::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

std::size_t OutgoingQueue::size() const {
  std::lock_guard lock(mutex_);
  return detections_.count + heartbeats_.count;
}

}  // namespace ugvwatch::mqtt
