#include "ugvwatch/replay/laser_recorder.hpp"

#include <algorithm>
#include <cstring>

namespace ugvwatch::replay {

LaserRecorder::LaserRecorder(RecordingWriter& writer)
    : writer_(
          kQueueSlots, "recorder", [](Slot& s) { s.bytes.reserve(kSlotBytes); },
          [&writer](const Slot& s) { return writer.append_laser(s.type, s.host_ns, s.bytes); }) {}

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
  // Larger events are split, so each record fits a preallocated slot.
  do {
    const auto n = std::min(bytes.size(), kSlotBytes);
    Slot* slot = writer_.acquire();
    if (slot == nullptr) return;
    slot->type = type;
    slot->host_ns = host_ns;
    slot->bytes.resize(n);
    if (n > 0) std::memcpy(slot->bytes.data(), bytes.data(), n);
    writer_.publish(slot);
    ++events_;
    bytes = bytes.subspan(n);
  } while (!bytes.empty());
}

void LaserRecorder::stop() {
  writer_.stop();
}

LaserRecorderCounters LaserRecorder::counters() const {
  return {events_.load(), writer_.overflows(), writer_.failures()};
}

std::string LaserRecorder::last_error() const {
  return writer_.last_error();
}

}  // namespace ugvwatch::replay
