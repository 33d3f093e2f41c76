// A warning whose cause repeats at the rate of the data (a failing alarm destination fails every
// datagram, 40 a second; a garbled SCIP stream drops scan after scan) would flood the log and
// hide everything else in it. The first occurrence is logged at once, then at most one line per
// interval, which says how many occurrences were not logged since the line before
// (docs/reliability.md, "Logs"). Not thread-safe: one limiter per thread that reports.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace ugvwatch {

inline constexpr std::chrono::seconds kRepeatedWarningInterval{10};

class RepeatLimiter {
 public:
  explicit RepeatLimiter(std::chrono::nanoseconds interval = kRepeatedWarningInterval)
      : interval_ns_(interval.count()) {}

  // Counts one occurrence at `now_ns` (a monotonic clock); true if it is to be logged now, with
  // note() appended to its line.
  bool admit(std::int64_t now_ns);

  // After admit() returned true: " (N more since)" for the N occurrences not logged since the
  // previous line, or "" when there were none.
  [[nodiscard]] const std::string& note() const { return note_; }

  // Occurrences counted but not logged since the last line logged.
  [[nodiscard]] std::uint64_t suppressed() const { return suppressed_; }

 private:
  std::int64_t interval_ns_;
  bool logged_any_ = false;
  std::int64_t last_logged_ns_ = 0;
  std::uint64_t suppressed_ = 0;
  std::string note_;
};

}  // namespace ugvwatch
