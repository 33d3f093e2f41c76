#include "ugvwatch/hokuyo/scan_decoder.hpp"

#include <charconv>

#include "ugvwatch/hokuyo/scip_codec.hpp"
#include "ugvwatch/common/escape.hpp"

namespace ugvwatch::hokuyo {

bool is_scan_command(std::string_view command) {
  return command == "MD" || command == "MS" || command == "ME" || command == "GD" || command == "GS" ||
         command == "GE";
}

namespace {

bool decimal_field(std::string_view text, std::size_t pos, std::size_t width, int& out) {
  if (pos + width > text.size()) return false;
  const auto field = text.substr(pos, width);
  for (const char c : field) {
    if (c < '0' || c > '9') return false;
  }
  std::from_chars(field.data(), field.data() + field.size(), out);
  return true;
}

}  // namespace

std::optional<ScanRequest> parse_scan_echo(std::string_view echo_body) {
  if (echo_body.size() < 2 || !is_scan_command(echo_body.substr(0, 2))) return std::nullopt;
  ScanRequest r;
  r.command = std::string(echo_body.substr(0, 2));
  const std::size_t expected = r.streaming() ? 15 : 12;
  if (echo_body.size() != expected) return std::nullopt;
  if (!decimal_field(echo_body, 2, 4, r.start_step) || !decimal_field(echo_body, 6, 4, r.end_step) ||
      !decimal_field(echo_body, 10, 2, r.cluster)) {
    return std::nullopt;
  }
  if (r.streaming() &&
      (!decimal_field(echo_body, 12, 1, r.interval) || !decimal_field(echo_body, 13, 2, r.remaining_scans))) {
    return std::nullopt;
  }
  if (r.cluster == 0) r.cluster = 1;  // the specification treats cluster 00 as 1
  if (r.end_step < r.start_step) return std::nullopt;
  return r;
}

Status decode_scan(const ScipResponse& reply, const ScanRequest& request, DecodedScan& out) {
  if (reply.lines.empty()) return error_message("scan reply has no timestamp line");
  const auto stamp = verify_data_line(reply.lines[0]);
  // The checksum does not cover the alphabet: a valid sum over characters outside it is possible.
  const auto timestamp = stamp && stamp->size() == 4 ? decode_value(*stamp) : std::nullopt;
  if (!timestamp) return error_message("bad timestamp line " + quote_bytes(reply.lines[0]));
  out.timestamp_ms = *timestamp;

  const int width = request.encoding_width();
  const int per_step = request.with_intensity() ? 2 * width : width;
  const auto values = static_cast<std::size_t>(request.value_count());
  const std::size_t expected_chars = values * static_cast<std::size_t>(per_step);

  out.ranges_mm.resize(values);
  out.intensities.resize(request.with_intensity() ? values : 0);

  // Values may straddle line boundaries: carry the partial group over.
  char group[8];
  int in_group = 0;
  std::size_t value_index = 0;
  std::size_t chars = 0;
  for (std::size_t i = 1; i < reply.lines.size(); ++i) {
    const auto body = verify_data_line(reply.lines[i]);
    if (!body) return error_message("bad checksum on data line " + std::to_string(i));
    if (body->size() > static_cast<std::size_t>(kMaxDataLineLength)) {
      return error_message("data line " + std::to_string(i) + " is longer than 64 characters");
    }
    chars += body->size();
    if (chars > expected_chars) break;
    for (const char c : *body) {
      group[in_group++] = c;
      if (in_group != per_step) continue;
      const auto range = decode_value(std::string_view(group, static_cast<std::size_t>(width)));
      if (!range)
        return error_message("character outside the SCIP alphabet in data line " + std::to_string(i));
      out.ranges_mm[value_index] = *range;
      if (request.with_intensity()) {
        const auto intensity = decode_value(std::string_view(group + width, static_cast<std::size_t>(width)));
        if (!intensity)
          return error_message("character outside the SCIP alphabet in data line " + std::to_string(i));
        out.intensities[value_index] = *intensity;
      }
      ++value_index;
      in_group = 0;
    }
  }
  if (chars != expected_chars) {
    return error_message("scan has " + std::to_string(chars) + " data characters, expected " +
                         std::to_string(expected_chars) + " for steps " + std::to_string(request.start_step) +
                         ".." + std::to_string(request.end_step));
  }
  return {};
}

}  // namespace ugvwatch::hokuyo
