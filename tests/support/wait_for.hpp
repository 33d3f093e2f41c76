// Waiting for something another thread does, with a generous upper bound so that a broken driver
// fails the test instead of hanging it. Nothing here asserts how fast anything is.
#pragma once

#include <chrono>
#include <thread>

namespace ugvwatch::testing {

template <typename Predicate>
bool wait_for(Predicate&& done, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace ugvwatch::testing
