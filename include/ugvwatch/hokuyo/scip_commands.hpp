// Builders for the SCIP 2.0 commands the driver sends. Every command but SCIP2.0 carries a string
// tag, which the sensor echoes, so that replies are matched to this connection's own requests.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace ugvwatch::hokuyo {

// The steps a client asks for; an unset end is the sensor's own (AMIN or AMAX of its PP reply).
struct StepRange {
  std::optional<int> first;
  std::optional<int> last;
  friend bool operator==(const StepRange&, const StepRange&) = default;
};

struct StreamRequest {
  int start_step = 0;
  int end_step = 1080;
  int cluster = 1;
  int skip_scans = 0;  // scans skipped between two sent (0..9)
  int count = 0;       // 0: stream until QT
  bool intensities = false;
};

[[nodiscard]] std::string command_with_tag(std::string_view command, std::string_view tag);
[[nodiscard]] std::string stream_command(const StreamRequest& r, std::string_view tag);    // MD/ME
[[nodiscard]] std::string one_shot_command(const StreamRequest& r, std::string_view tag);  // GD/GE

}  // namespace ugvwatch::hokuyo
