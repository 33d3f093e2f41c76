// The MQTT client's own bounded queue of documents waiting for the broker (docs/mqtt.md, "When
// the broker is away"). libmosquitto's queue has no bound, so nothing goes into it before the
// broker can take it; documents wait here instead, in a fixed room:
// - detections: `detection_capacity` of them; a new one when full drops the oldest detection,
//   since a control station wants what is happening now more than what happened a minute ago;
// - heartbeats: a few, in a room of their own, so that a flood of detections never pushes out the
//   news that the node is alive (and the other way round); the oldest goes first there too.
// The slots are made once, each as large as a datagram can be: pushing copies into one, popping
// swaps it out, so neither allocates after construction (the pipeline thread pushes).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "ugvwatch/output/fleet_output.hpp"

namespace ugvwatch::mqtt {

struct QueuedDocument {
  output::DocumentKind kind = output::DocumentKind::detection;
  std::string payload;  // swapped with a slot: give it the capacity of a datagram once
};

struct QueueCounters {
  std::uint64_t pushed = 0;
  std::uint64_t dropped_detections = 0;
  std::uint64_t dropped_heartbeats = 0;
};

class OutgoingQueue {
 public:
  OutgoingQueue(std::size_t detection_capacity, std::size_t heartbeat_capacity);

  // Never waits for the consumer: when the document's room is full its oldest one is dropped.
  // A document longer than a datagram can be is cut to that length (the encoder never makes one).
  void push(output::DocumentKind kind, std::string_view payload);

  // The oldest document of either kind into `out`, waiting up to `timeout` for one; false when
  // none came or the queue is closed.
  bool pop(QueuedDocument& out, std::chrono::milliseconds timeout);

  // Ends every wait of pop(), now and later: the consumer is stopping.
  void close();

  [[nodiscard]] QueueCounters counters() const;
  [[nodiscard]] std::size_t size() const;

 private:
  struct Room {
    std::vector<std::string> slots;
    std::vector<std::uint64_t> order;  // push number of each slot's document
    std::size_t head = 0;
    std::size_t count = 0;
    explicit Room(std::size_t capacity);
    // Puts `payload` in the next slot, dropping the oldest first when full; true if it dropped.
    bool push(std::string_view payload, std::uint64_t number);
    void pop_into(std::string& out);
    [[nodiscard]] std::uint64_t oldest() const { return order[head]; }
  };

  mutable std::mutex mutex_;
  std::condition_variable ready_;
  Room detections_;
  Room heartbeats_;
  QueueCounters counters_;
  bool closed_ = false;
};

}  // namespace ugvwatch::mqtt
