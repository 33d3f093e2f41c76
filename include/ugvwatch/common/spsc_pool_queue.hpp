// A bounded single-producer single-consumer hand-over of preallocated objects.
//
// The producer (a driver thread) never blocks and never allocates: it takes a free slot, fills it,
// and publishes it; when no slot is free the item is not taken and the producer counts a drop.
// The consumer pops published slots in order and gives them back when done. Both directions are
// Boost.Lockfree SPSC queues of slot indices. A semaphore only wakes the consumer: the queue's
// own (pop_for), or a Wakeup shared with other queues (try_pop, for a consumer of several).
#pragma once

#include <boost/lockfree/spsc_queue.hpp>
#include <chrono>
#include <cstdint>
#include <memory>
#include <semaphore>
#include <vector>

#include "ugvwatch/common/wakeup.hpp"

namespace ugvwatch::common {

template <typename T>
class SpscPoolQueue {
 public:
  explicit SpscPoolQueue(std::size_t capacity, Wakeup* shared_wakeup = nullptr)
      : slots_(capacity), free_(capacity), ready_(capacity), available_(0), shared_wakeup_(shared_wakeup) {
    for (std::size_t i = 0; i < capacity; ++i) free_.push(static_cast<std::uint32_t>(i));
  }

  // Producer side.
  [[nodiscard]] T* try_acquire() {
    std::uint32_t index = 0;
    return free_.pop(index) ? &slots_[index] : nullptr;
  }
  void publish(T* slot) {
    ready_.push(index_of(slot));
    if (shared_wakeup_ != nullptr) {
      shared_wakeup_->notify();
    } else {
      available_.release();
    }
  }

  // Consumer side, with a shared Wakeup: the next published slot or nullptr, without waiting.
  [[nodiscard]] T* try_pop() {
    std::uint32_t index = 0;
    return ready_.pop(index) ? &slots_[index] : nullptr;
  }

  // Consumer side, without a shared Wakeup: the next published slot, waiting at most `timeout`;
  // nullptr if none.
  [[nodiscard]] T* pop_for(std::chrono::microseconds timeout) {
    if (!available_.try_acquire_for(timeout)) return nullptr;
    std::uint32_t index = 0;
    ready_.pop(index);
    return &slots_[index];
  }
  void release(T* slot) { free_.push(index_of(slot)); }

  [[nodiscard]] std::size_t capacity() const { return slots_.size(); }
  // Published and not yet popped; approximate while the producer runs.
  [[nodiscard]] std::size_t backlog() const { return ready_.read_available(); }

 private:
  std::uint32_t index_of(const T* slot) const { return static_cast<std::uint32_t>(slot - slots_.data()); }

  std::vector<T> slots_;
  boost::lockfree::spsc_queue<std::uint32_t> free_;
  boost::lockfree::spsc_queue<std::uint32_t> ready_;
  std::counting_semaphore<> available_;
  Wakeup* shared_wakeup_;
};

}  // namespace ugvwatch::common
