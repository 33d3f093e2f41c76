// The writer thread of a recorder. A driver thread copies what it records into a preallocated slot
// and publishes it; the writer thread appends it to the recording. Disk latency (or a full disk)
// never reaches the driver: when the writer falls behind by more than the slots hold, what does
// not fit is dropped and counted.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "ugvwatch/common/logging.hpp"
#include "ugvwatch/common/spsc_pool_queue.hpp"
#include "ugvwatch/replay/result.hpp"

namespace ugvwatch::replay {

template <typename Slot>
class SlotWriter {
 public:
  // `reserve` prepares every slot once, before the thread starts, so that recording allocates
  // nothing afterwards; `write` appends one slot on the writer thread. `name` prefixes the log.
  SlotWriter(std::size_t slots, std::string name, const std::function<void(Slot&)>& reserve,
             std::function<Status(const Slot&)> write)
      : name_(std::move(name)), write_(std::move(write)), queue_(std::max<std::size_t>(slots, 1)) {
    std::vector<Slot*> taken;
    while (Slot* s = queue_.try_acquire()) {
      reserve(*s);
      taken.push_back(s);
    }
    for (Slot* s : taken) queue_.release(s);
    thread_ = std::thread([this] { write_loop(); });
  }
  ~SlotWriter() { stop(); }
  SlotWriter(const SlotWriter&) = delete;
  SlotWriter& operator=(const SlotWriter&) = delete;

  // Producer side (one thread): a free slot to fill and publish; nullptr once stopping, or when
  // every slot is taken (counted as an overflow).
  [[nodiscard]] Slot* acquire() {
    if (stopping_.load(std::memory_order_relaxed)) return nullptr;
    Slot* slot = queue_.try_acquire();
    if (slot == nullptr) ++overflows_;
    return slot;
  }
  void publish(Slot* slot) { queue_.publish(slot); }

  // Writes what is published, then stops the thread. Later slots are not taken.
  void stop() {
    if (!thread_.joinable()) return;
    stopping_ = true;
    // The thread leaves only after a wait that found the queue empty with stopping_ already set,
    // so every slot published before stop() is written.
    thread_.join();
  }

  [[nodiscard]] std::uint64_t overflows() const { return overflows_.load(); }
  [[nodiscard]] std::uint64_t failures() const { return failures_.load(); }
  [[nodiscard]] std::string last_error() const {
    std::lock_guard lock(error_mutex_);
    return last_error_;
  }

 private:
  void write_loop() {
    for (;;) {
      Slot* slot = queue_.pop_for(std::chrono::milliseconds(50));
      if (slot == nullptr) {
        if (stopping_.load()) break;
        continue;
      }
      // An exception is a failed write like any other (docs/reliability.md): counted, and the
      // thread goes on.
      Status status;
      try {
        status = write_(*slot);
      } catch (const std::exception& e) {
        status = Error{std::string("writing failed: ") + e.what()};
      }
      queue_.release(slot);
      if (!status.ok()) {
        if (failures_++ % 100 == 0) spdlog::error("{}: {}", name_, status.error().message);
        std::lock_guard lock(error_mutex_);
        last_error_ = status.error().message;
      }
    }
  }

  const std::string name_;
  const std::function<Status(const Slot&)> write_;
  common::SpscPoolQueue<Slot> queue_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> overflows_{0};
  std::atomic<std::uint64_t> failures_{0};
  mutable std::mutex error_mutex_;
  std::string last_error_;
  std::thread thread_;  // last: it starts after everything it uses
};

}  // namespace ugvwatch::replay
