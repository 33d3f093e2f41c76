// Alarm datagrams as a client receives them: arbitrary bytes into output::parse_datagram.
//
// A message that parses must re-encode, and the encoding must parse back to the same message, with
// two exceptions the format makes: numbers are written with fixed decimals (so they come back
// rounded, by at most half a unit of the last decimal), and a detection whose humans no longer fit
// in 1400 bytes once re-encoded keeps the nearest of them and is marked truncated. Rounded once, a
// message is stable: encoding it again gives the very same text.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>

#include "fuzz_targets.hpp"
#include "ugvwatch/output/datagram_encoder.hpp"
#include "ugvwatch/output/datagram_parser.hpp"

namespace ugvwatch::fuzz {

namespace {

using output::DetectionMessage;
using output::HeartbeatMessage;
using output::HumanReport;

// `written` is `original` after fixed-point formatting with `decimals` digits and parsing back.
bool rounded(double original, double written, int decimals) {
  const double half_unit = 0.5 * std::pow(10.0, -decimals);
  return std::abs(original - written) <= half_unit * (1 + 1e-9) + std::abs(original) * 1e-15;
}
bool rounded(const std::optional<double>& original, const std::optional<double>& written, int decimals) {
  if (original.has_value() != written.has_value()) return false;
  return !original || rounded(*original, *written, decimals);
}

bool same_human(const HumanReport& a, const HumanReport& b) {
  return a.id == b.id && rounded(a.x, b.x, 2) && rounded(a.y, b.y, 2) && rounded(a.range, b.range, 2) &&
         rounded(a.bearing_deg, b.bearing_deg, 1) && rounded(a.p_laser, b.p_laser, 3) &&
         rounded(a.p_camera, b.p_camera, 3) && rounded(a.p, b.p, 3) && a.in_camera == b.in_camera &&
         rounded(a.vx, b.vx, 2) && rounded(a.vy, b.vy, 2);
}

output::AlarmMessage reparse(std::string_view text) {
  auto parsed = output::parse_datagram(text);
  if (!parsed) broken("the encoder wrote a datagram the parser refuses: " + parsed.error().to_string());
  return std::move(parsed).value();
}

void round_trip(const DetectionMessage& message) {
  output::DatagramEncoder encoder;
  const auto encoded = encoder.encode(message);
  if (!encoded) {
    // Only a node name too long for any datagram once escaped (e.g. \n written as \u000a).
    require(encoded.error().message.find("without humans already takes") != std::string::npos,
            "a parsed detection re-encodes, unless its fixed part alone is too large");
    return;
  }
  const std::string first(*encoded);
  require(first.size() <= output::max_datagram_bytes, "an encoded datagram fits the limit");
  const auto left_out = encoder.humans_left_out();
  const auto reparsed = reparse(first);
  const auto* again = std::get_if<DetectionMessage>(&reparsed);
  require(again != nullptr, "a detection comes back as a detection");
  const DetectionMessage back = *again;
  require(back.node == message.node && back.seq == message.seq && back.stamp_ns == message.stamp_ns &&
              back.sent_ns == message.sent_ns && back.fusion == message.fusion && back.alarm == message.alarm,
          "a detection's fields other than the humans come back unchanged");
  require(back.truncated == (message.truncated || left_out > 0),
          "truncated is kept, or set when humans are left out");
  require(back.humans.size() + left_out == message.humans.size(),
          "every human is written or counted as left out");
  std::vector<std::size_t> nearest_first(message.humans.size());
  std::iota(nearest_first.begin(), nearest_first.end(), std::size_t{0});
  std::stable_sort(nearest_first.begin(), nearest_first.end(), [&](std::size_t a, std::size_t b) {
    return message.humans[a].range < message.humans[b].range;
  });
  for (std::size_t i = 0; i < back.humans.size(); ++i)
    require(same_human(message.humans[nearest_first[i]], back.humans[i]),
            "the humans come back nearest first, rounded to their decimals");
  output::DatagramEncoder second_encoder;
  const auto second = second_encoder.encode(back);
  require(second.ok() && *second == first, "a re-encoded detection is stable");
}

void round_trip(const HeartbeatMessage& message) {
  output::DatagramEncoder encoder;
  const auto encoded = encoder.encode(message);
  if (!encoded) {
    // A rate like 1e300 written with fixed decimals has hundreds of digits.
    require(encoded.error().message.find("a number is too large to write") != std::string::npos,
            "a parsed heartbeat re-encodes, unless a number has too many digits to fit");
    return;
  }
  const std::string first(*encoded);
  const auto reparsed = reparse(first);
  const auto* again = std::get_if<HeartbeatMessage>(&reparsed);
  require(again != nullptr, "a heartbeat comes back as a heartbeat");
  const HeartbeatMessage back = *again;
  require(back.node == message.node && back.seq == message.seq && back.sent_ns == message.sent_ns &&
              back.laser == message.laser && back.camera == message.camera &&
              back.dropped_scans == message.dropped_scans && back.dropped_frames == message.dropped_frames &&
              back.shedding == message.shedding && back.send_errors == message.send_errors,
          "a heartbeat's exact fields come back unchanged");
  require(rounded(message.scans_hz, back.scans_hz, 1) && rounded(message.frames_hz, back.frames_hz, 1) &&
              rounded(message.cycles_hz, back.cycles_hz, 1) &&
              rounded(message.latency_ms_p99, back.latency_ms_p99, 2) &&
              rounded(message.uptime_s, back.uptime_s, 1),
          "a heartbeat's rates come back rounded to their decimals");
  output::DatagramEncoder second_encoder;
  const auto second = second_encoder.encode(back);
  require(second.ok() && *second == first, "a re-encoded heartbeat is stable");
}

}  // namespace

void fuzz_datagram(Input input) {
  const std::string_view text(reinterpret_cast<const char*>(input.data()), input.size());
  const auto parsed = output::parse_datagram(text);
  if (!parsed) {
    require(!parsed.error().field.empty() && !parsed.error().problem.empty(),
            "an error names a field and a problem");
    return;
  }
  std::visit([](const auto& message) { round_trip(message); }, parsed.value());
}

}  // namespace ugvwatch::fuzz
