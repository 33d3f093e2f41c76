// Decodes the data of an MD/MS/ME/GD/GS/GE reply into ranges (and intensities).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ugvwatch/common/result.hpp"
#include "ugvwatch/hokuyo/scip_response.hpp"

namespace ugvwatch::hokuyo {

// The parameters echoed by a scan command: "MD" start(4) end(4) cluster(2) interval(1) count(2).
struct ScanRequest {
  std::string command;  // MD, MS, ME, GD, GS or GE
  int start_step = 0;
  int end_step = 0;
  int cluster = 1;
  int interval = 0;         // streaming commands only
  int remaining_scans = 0;  // streaming commands only; 0 = unlimited

  [[nodiscard]] bool streaming() const { return command[0] == 'M'; }
  [[nodiscard]] bool with_intensity() const { return command[1] == 'E'; }
  [[nodiscard]] int encoding_width() const { return command[1] == 'S' ? 2 : 3; }
  [[nodiscard]] int value_count() const { return (end_step - start_step) / cluster + 1; }
};

[[nodiscard]] bool is_scan_command(std::string_view command);

// Parses the echo of a scan command; std::nullopt if it is not one or a field is malformed.
[[nodiscard]] std::optional<ScanRequest> parse_scan_echo(std::string_view echo_body);

struct DecodedScan {
  std::uint32_t timestamp_ms = 0;  // the raw 24-bit device timestamp
  std::vector<std::uint32_t> ranges_mm;
  std::vector<std::uint32_t> intensities;
};

// Decodes `reply` (which must carry data: status "99" for M*, "00" for G*) into `out`, reusing its
// buffers. The error says why the scan must be dropped.
[[nodiscard]] Status decode_scan(const ScipResponse& reply, const ScanRequest& request, DecodedScan& out);

}  // namespace ugvwatch::hokuyo
