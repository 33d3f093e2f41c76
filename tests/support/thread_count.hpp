// How many threads this process has, from the kernel's own list (/proc/self/task): a thread that
// outlives the object that started it shows up here whoever started it.
#pragma once

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <thread>

namespace ugvwatch::testing {

inline std::size_t thread_count() {
  // ThreadSanitizer starts a background thread of its own at the process's first pthread_create:
  // one thread started and joined before the first count keeps it out of any difference.
  [[maybe_unused]] static const bool runtime_threads_started = [] {
    std::thread([] {}).join();
    return true;
  }();
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/task")) ++n;
  return n;
}

// A thread that has returned leaves the list shortly after its join; a thread still running never.
inline bool thread_count_settles_at(std::size_t expected, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (thread_count() != expected) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace ugvwatch::testing
