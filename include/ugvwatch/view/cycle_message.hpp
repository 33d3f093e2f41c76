// The JSON messages `ugvwatch view` sends to its page (docs/view.md, "Messages"): one "cycle"
// message per processed scan, with what the detector saw and decided, and "image" messages with
// the camera frame as a small JPEG.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "ugvwatch/frame.hpp"
#include "ugvwatch/output/alarm_types.hpp"
#include "ugvwatch/pipeline/cycle.hpp"

namespace ugvwatch::view {

// The alarm zone, drawn on the page (vehicle frame, metres).
struct ZoneOutline {
  double x_min = 0;
  double x_max = 0;
  double y_min = 0;
  double y_max = 0;
  [[nodiscard]] bool contains(double x, double y) const {
    return x >= x_min && x <= x_max && y >= y_min && y <= y_max;
  }
};

// How a replay is being played, shown by the page's controls.
struct ReplayState {
  bool paused = false;
  double speed = 1.0;
};

struct CycleMessageInput {
  const pipeline::CycleResult& cycle;         // with its scan (CycleResult::scan) for the points
  const output::DetectionMessage& detection;  // the humans as reported (ids, velocities)
  std::optional<std::uint64_t> datagram_seq;  // of the cycle's detection datagram, if one was sent
  bool tracking = false;
  ZoneOutline zone;
  std::optional<ReplayState> replay;  // unset: a live stream
};

// The "cycle" message; appended to `out` (cleared first), whose storage is reused.
void cycle_message(const CycleMessageInput& input, std::string& out);

struct ImageOptions {
  int max_width = 320;  // frames wider than this are scaled down (the page shows a small view)
  int jpeg_quality = 70;
};

// The "image" message: `frame` (mono8) as a base64 JPEG, with the frame's own size, which the
// regions of the cycle messages are in. Throws cv::Exception if OpenCV cannot encode it.
[[nodiscard]] std::string image_message(const Frame& frame, const ImageOptions& options = {});

// Standard base64 (RFC 4648, with padding).
[[nodiscard]] std::string base64(const std::uint8_t* data, std::size_t size);

}  // namespace ugvwatch::view
