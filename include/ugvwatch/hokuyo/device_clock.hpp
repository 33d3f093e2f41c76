// Maps the sensor's 24-bit millisecond counter onto the host's CLOCK_REALTIME.
//
// Three parts, in the spirit of urg_stamped:
//  1. Unwrapping: the counter wraps every 2^24 ms (4.66 h); it is extended into a 64-bit value that
//     only increases, across wraps and across reconnects. After a reconnect the new counter is
//     placed where the old mapping says it should be: if it fits the old counter plus a whole number
//     of wraps (within kSameClockToleranceMs) it is the same clock; otherwise the sensor rebooted and
//     its counter restarted, and it is shifted so that the unwrapped value continues in host time.
//  2. Offset: a TM1 exchange gives (host send, host receive, device ms); the sample with the smallest
//     round trip bounds the offset best, its midpoint is taken as the host time of the device value.
//  3. Drift: while streaming, every scan's (device stamp, host receive time) pair is a delayed
//     observation of the mapping. The minimum delay per window traces the mapping plus a constant
//     transport latency; a robust line through the recent window minima gives the drift, and the
//     latency constant is fixed against the TM offset when streaming starts.
// Without a TM exchange (a sensor that refuses TM), the first scans set the offset, assuming that a
// scan arrives one scan period after its stamp.
#pragma once

#include <cstdint>
#include <limits>
#include <boost/circular_buffer.hpp>
#include <optional>

namespace ugvwatch::hokuyo {

class DeviceClock {
 public:
  static constexpr std::int64_t kWrapMs = std::int64_t{1} << 24;
  static constexpr std::int64_t kSameClockToleranceMs = 2000;
  static constexpr std::int64_t kWindowNs = 1'000'000'000;   // one minimum per second of device time
  static constexpr std::size_t kMaxWindows = 60;               // drift fitted over the last minute
  static constexpr std::size_t kMinWindowsForDrift = 5;

  explicit DeviceClock(std::int64_t scan_period_ns = 25'000'000) : scan_period_ns_(scan_period_ns) {}

  void set_scan_period(std::int64_t scan_period_ns) { scan_period_ns_ = scan_period_ns; }

  // A new connection starts: time-sync samples follow, then scans.
  void begin_session();
  void add_sync_sample(std::int64_t host_sent_ns, std::int64_t host_received_ns, std::uint32_t raw_device_ms);
  // Chooses the best sample of this session and anchors the unwrapping; no-op without samples.
  void finish_sync();

  struct Stamp {
    std::int64_t device_ms;  // unwrapped
    std::int64_t host_ns;    // estimated CLOCK_REALTIME of the device time
  };
  // A scan's raw stamp and the host time its last byte arrived.
  Stamp on_scan(std::uint32_t raw_device_ms, std::int64_t received_ns);

  // Current estimate, for diagnostics and tests.
  // How much faster the device clock runs than the host's, in parts per million.
  [[nodiscard]] double drift_ppm() const { return -drift_ / (1.0 + drift_) * 1e6; }
  [[nodiscard]] std::optional<std::int64_t> best_round_trip_ns() const { return best_rtt_ns_; }
  [[nodiscard]] bool synchronised() const { return anchored_; }
  [[nodiscard]] std::int64_t host_ns_of(std::int64_t unwrapped_device_ms) const;

 private:
  struct SyncSample {
    std::int64_t host_mid_ns;
    std::int64_t rtt_ns;
    std::uint32_t raw_ms;
  };
  struct WindowMinimum {
    std::int64_t device_ns;
    std::int64_t apparent_offset_ns;  // received - device time
  };

  void anchor(std::uint32_t raw_ms, std::int64_t host_ns);
  std::int64_t unwrap(std::uint32_t raw_ms, std::int64_t received_ns);
  void track_drift(std::int64_t device_ns, std::int64_t received_ns);
  std::int64_t unwrap_counter(std::uint32_t raw_ms, std::int64_t received_ns);
  void refit();

  std::int64_t scan_period_ns_;

  // Unwrapping.
  bool anchored_ = false;
  bool session_anchored_ = false;
  std::int64_t epoch_ms_ = 0;
  std::uint32_t last_raw_ms_ = 0;
  std::int64_t last_unwrapped_ms_ = -1;
  // The first scan after a TM anchor may have started before the last TM1 sample (a stream command
  // sent within the scan that was under way): a stamp a little behind the anchor is that scan.
  bool first_scan_after_sync_ = false;
  std::int64_t last_scan_ms_ = std::numeric_limits<std::int64_t>::min();

  // Mapping: host_ns = device_ns + offset_ns_ + drift_ * (device_ns - reference_device_ns_).
  std::int64_t offset_ns_ = 0;
  double drift_ = 0.0;
  std::int64_t reference_device_ns_ = 0;

  std::deque<SyncSample> session_samples_;
  std::optional<std::int64_t> best_rtt_ns_;

  // Drift tracking.
  std::optional<std::int64_t> latency_ns_;  // constant transport latency, fixed once per session
  std::int64_t sync_offset_ns_ = 0;          // the offset the TM exchange (or bootstrap) gave
  // The last kMaxWindows, the oldest overwritten: a ring, so that a scan never allocates.
  boost::circular_buffer<WindowMinimum> windows_{kMaxWindows};
  std::optional<WindowMinimum> current_window_;
};

}  // namespace ugvwatch::hokuyo
