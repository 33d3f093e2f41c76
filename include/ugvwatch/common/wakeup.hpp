// Wakes one consumer thread that waits on several queues. Producers only ever notify (a
// semaphore release: no lock, no wait); the consumer waits with a timeout, then polls its queues.
#pragma once

#include <chrono>
#include <semaphore>

namespace ugvwatch::common {

class Wakeup {
 public:
  void notify() { pending_.release(); }
  // True if notified within `timeout`. A notification may cover several items: always poll all.
  bool wait_for(std::chrono::microseconds timeout) { return pending_.try_acquire_for(timeout); }

 private:
  std::counting_semaphore<> pending_{0};
};

}  // namespace ugvwatch::common
