// Alarm messages as the UTF-8 JSON text of docs/alarms.md: the contract's field names in its order,
// fixed decimals (x, y, range, vx, vy: 2; bearing_deg: 1; probabilities: 3), at most 1400 bytes.
// Humans are written nearest first; those that do not fit are left out and `"truncated":true` is
// added. One encoder reuses its buffers, so after the first datagrams it no longer allocates.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "ugvwatch/output/alarm_types.hpp"
#include "ugvwatch/output/result.hpp"

namespace ugvwatch::output {

class DatagramEncoder {
 public:
  DatagramEncoder();

  // The datagram text, valid until the next call. An error names the field when a number is not
  // finite (JSON has no NaN) or when even the message without humans exceeds the limit.
  Result<std::string_view> encode(const DetectionMessage& message);
  Result<std::string_view> encode(const HeartbeatMessage& message);

  // Humans left out of the last detection datagram because they did not fit.
  [[nodiscard]] std::size_t humans_left_out() const { return humans_left_out_; }

 private:
  std::string text_;
  std::string human_;
  std::vector<std::size_t> order_;
  std::size_t humans_left_out_ = 0;
};

}  // namespace ugvwatch::output
