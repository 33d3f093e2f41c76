// Records the laser connection verbatim: every transport event of the driver goes into laser.rec.
//
// The driver calls it on its I/O thread, so an event is only copied into a preallocated slot and
// handed to a writer thread of the recorder's own; disk latency (or a full disk) never reaches the
// sensor connection. If the writer falls behind by more than the queue holds, events are dropped
// and counted (replay then loses the scans they carried; the decoder resynchronises).
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "ugvwatch/hokuyo/transport_events.hpp"
#include "ugvwatch/replay/format.hpp"
#include "ugvwatch/replay/recording_writer.hpp"
#include "ugvwatch/replay/slot_writer.hpp"

namespace ugvwatch::replay {

struct LaserRecorderCounters {
  std::uint64_t events = 0;         // handed to the writer
  std::uint64_t queue_overflows = 0;  // dropped because the writer was behind
  std::uint64_t write_failures = 0;   // the writer reported an error (disk full, I/O)
};

class LaserRecorder final : public hokuyo::TransportEventSink {
 public:
  static constexpr std::size_t kQueueSlots = 512;
  static constexpr std::size_t kSlotBytes = 16 * 1024;  // the driver reads at most this per event

  // The recorder writes through `writer`, which must outlive it.
  explicit LaserRecorder(RecordingWriter& writer);
  ~LaserRecorder() override;
  LaserRecorder(const LaserRecorder&) = delete;
  LaserRecorder& operator=(const LaserRecorder&) = delete;

  void on_connected(std::int64_t host_ns, std::string_view address) override;
  void on_sent(std::int64_t host_ns, std::span<const char> bytes) override;
  void on_received(std::int64_t host_ns, std::span<const char> bytes) override;
  void on_disconnected(std::int64_t host_ns, std::string_view reason) override;

  // Writes what is queued, then stops the writer thread. Later events are ignored.
  void stop();

  [[nodiscard]] LaserRecorderCounters counters() const;
  [[nodiscard]] std::string last_error() const;

 private:
  struct Slot {
    LaserEventType type = LaserEventType::received;
    std::int64_t host_ns = 0;
    std::vector<std::byte> bytes;
  };

  void push(LaserEventType type, std::int64_t host_ns, std::span<const char> bytes);

  std::atomic<std::uint64_t> events_{0};
  SlotWriter<Slot> writer_;
};

}  // namespace ugvwatch::replay
