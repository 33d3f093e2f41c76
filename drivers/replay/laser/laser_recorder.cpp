#include "ugvwatch/replay/laser_recorder.hpp"

#include <algorithm>
#include <cstring>

#include "ugvwatch/common/logging.hpp"

namespace ugvwatch::replay {

LaserRecorder::LaserRecorder(RecordingWriter& writer) : writer_(writer), queue_(kQueueSlots) {
  // Reserve every slot up front: after this, recording allocates nothing.
  std::vector<Slot*> taken;
  while (Slot* s = queue_.try_acquire()) {
    s->bytes.reserve(kSlotBytes);
    taken.push_back(s);
  }
  for (Slot* s : taken) queue_.release(s);
  thread_ = std::thread([this] { write_loop(); });
}

LaserRecorder::~LaserRecorder() { stop(); }

void LaserRecorder::on_connected(std::int64_t host_ns, std::string_view address) {
  push(LaserEventType::connected, host_ns, address);
}
void LaserRecorder::on_sent(std::int64_t host_ns, std::span<const char> bytes) {
  push(LaserEventType::sent, host_ns, bytes);
}
void LaserRecorder::on_received(std::int64_t host_ns, std::span<const char> bytes) {
  push(LaserEventType::received, host_ns, bytes);
}
void LaserRecorder::on_disconnected(std::int64_t host_ns, std::string_view reason) {
  push(LaserEventType::disconnected, host_ns, reason);
}

void LaserRecorder::push(LaserEventType type, std::int64_t host_ns, std::span<const char> bytes) {
  if (stopping_.load(std::memory_order_relaxed)) return;
  // Larger events are split, so each record fits a preallocated slot.
  do {
    const auto n = std::min(bytes.size(), kSlotBytes);
    Slot* slot = queue_.try_acquire();
    if (slot == nullptr) {
      ++overflows_;
      return;
    }
    slot->type = type;
    slot->host_ns = host_ns;
    slot->bytes.resize(n);
    if (n > 0) std::memcpy(slot->bytes.data(), bytes.data(), n);
    queue_.publish(slot);
    ++events_;
    bytes = bytes.subspan(n);
  } while (!bytes.empty());
}

void LaserRecorder::write_loop() {
  for (;;) {
    Slot* slot = queue_.pop_for(std::chrono::milliseconds(50));
    if (slot == nullptr) {
      if (stopping_.load()) break;
      continue;
    }
    // An exception is a failed write like any other (docs/reliability.md): counted, and the
    // writer thread goes on.
    replay::Status status;
    try {
      status = writer_.append_laser(slot->type, slot->host_ns, slot->bytes);
    } catch (const std::exception& e) {
      status = replay::Error{std::string("writing failed: ") + e.what()};
    }
    queue_.release(slot);
    if (!status.ok()) {
      if (failures_++ % 100 == 0) spdlog::error("recorder: {}", status.error().message);
      std::lock_guard lock(error_mutex_);
      last_error_ = status.error().message;
    }
  }
}

void LaserRecorder::stop() {
  if (!thread_.joinable()) return;
  stopping_ = true;
  thread_.join();
  // The writer loop leaves only when the queue was empty after stopping_ was set.
}

LaserRecorderCounters LaserRecorder::counters() const {
  return {events_.load(), overflows_.load(), failures_.load()};
}

std::string LaserRecorder::last_error() const {
  std::lock_guard lock(error_mutex_);
  return last_error_;
}

}  // namespace ugvwatch::replay
