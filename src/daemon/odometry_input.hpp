// The robot's odometry, received as UDP/JSON datagrams (docs/alarms.md, "Odometry input"), for the
// tracker: the latest planar speed and yaw rate. A thread of its own receives and validates; a
// datagram that is not a valid odometry message is counted, logged (rate-limited) and ignored, so
// that nothing another host sends can change what the daemon does beyond the odometry itself.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "ugvwatch/common/result.hpp"
#include "ugvwatch/output/datagram_receiver.hpp"

namespace ugvwatch::daemon {

struct OdometrySample {
  double speed_mps = 0.0;     // forward, along the laser's x axis
  double yaw_rate_rps = 0.0;  // counter-clockwise seen from above
  std::int64_t received_ns = 0;
};

// What a datagram says (received_ns unset), or why it is not an odometry message.
[[nodiscard]] Result<OdometrySample> parse_odometry(std::string_view datagram);

class OdometryInput {
 public:
  // Binds to `address` ("ADDR:PORT"); the error names the address and the reason.
  static output::Result<std::unique_ptr<OdometryInput>> open(const std::string& address);
  ~OdometryInput();
  OdometryInput(const OdometryInput&) = delete;
  OdometryInput& operator=(const OdometryInput&) = delete;

  // The newest sample if it arrived within `max_age_ns` of `now_ns` (CLOCK_REALTIME): older
  // odometry describes a motion that may have ended, so none is better.
  [[nodiscard]] std::optional<OdometrySample> latest(std::int64_t now_ns, std::int64_t max_age_ns) const;
  [[nodiscard]] std::uint64_t accepted() const { return accepted_.load(); }
  [[nodiscard]] std::uint64_t rejected() const { return rejected_.load(); }

 private:
  explicit OdometryInput(std::unique_ptr<output::DatagramReceiver> receiver);
  void run();
  void receive_one();

  std::unique_ptr<output::DatagramReceiver> receiver_;
  mutable std::mutex mutex_;
  std::optional<OdometrySample> latest_;
  std::atomic<std::uint64_t> accepted_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace ugvwatch::daemon
