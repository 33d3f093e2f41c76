#include "ugvwatch/hokuyo/sensor_info.hpp"

#include <charconv>
#include <numbers>

#include "ugvwatch/common/escape.hpp"
#include "ugvwatch/common/result.hpp"
#include "ugvwatch/hokuyo/scip_codec.hpp"

namespace ugvwatch::hokuyo {

ScanGeometry SensorParameters::geometry(int scan_first_step) const {
  ScanGeometry g;
  g.first_step = scan_first_step;
  g.angle_increment_rad = angular_resolution > 0 ? 2.0 * std::numbers::pi / angular_resolution : 0.0;
  g.angle_of_step0_rad = -static_cast<double>(front_step) * g.angle_increment_rad;
  g.min_range_mm = min_range_mm;
  g.max_range_mm = max_range_mm;
  g.scan_period_ns = rpm > 0 ? 60'000'000'000LL / rpm : 0;
  return g;
}

Result<std::map<std::string, std::string>> parse_info_reply(const ScipResponse& reply) {
  std::map<std::string, std::string> fields;
  for (const auto& line : reply.lines) {
    const auto body = verify_parameter_line(line);
    if (!body) {
      return error_message("bad checksum or format in " + escape_bytes(reply.command()) + " line " +
                           quote_bytes(line));
    }
    const auto colon = body->find(':');
    if (colon == std::string_view::npos) {
      return error_message(escape_bytes(reply.command()) + " line " + quote_bytes(line) + " has no ':'");
    }
    fields.emplace(std::string(body->substr(0, colon)), std::string(body->substr(colon + 1)));
  }
  return fields;
}

namespace {

template <typename T>
Status parse_number(const std::map<std::string, std::string>& fields, const char* key, T& out) {
  const auto it = fields.find(key);
  if (it == fields.end()) return error_message(std::string("PP reply has no ") + key);
  // SCAN is sometimes followed by a unit or comment ("2400" or "2400 rpm"); take the leading number.
  const auto& text = it->second;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  if (ec != std::errc() || ptr == text.data()) {
    return error_message(std::string("PP field ") + key + " is not a number: " + quote_bytes(text));
  }
  return {};
}

}  // namespace

Result<SensorParameters> parse_parameters(const ScipResponse& reply) {
  const auto info = parse_info_reply(reply);
  if (!info) return info.errors();
  const auto& fields = info.value();
  SensorParameters p;
  if (const auto it = fields.find("MODL"); it != fields.end()) p.model = it->second;
  // All fields are read; the first one in this order that fails is the one reported.
  const Status parsed[] = {parse_number(fields, "DMIN", p.min_range_mm),
                           parse_number(fields, "DMAX", p.max_range_mm),
                           parse_number(fields, "ARES", p.angular_resolution),
                           parse_number(fields, "AMIN", p.first_step),
                           parse_number(fields, "AMAX", p.last_step),
                           parse_number(fields, "AFRT", p.front_step),
                           parse_number(fields, "SCAN", p.rpm)};
  for (const auto& field : parsed) {
    if (!field) return field.errors();
  }
  if (p.angular_resolution <= 0 || p.last_step < p.first_step || p.rpm <= 0 || p.max_range_mm <= p.min_range_mm) {
    return error_message("PP values are inconsistent (ARES " + std::to_string(p.angular_resolution) +
                         ", AMIN " + std::to_string(p.first_step) + ", AMAX " + std::to_string(p.last_step) +
                         ", SCAN " + std::to_string(p.rpm) + ")");
  }
  return p;
}

}  // namespace ugvwatch::hokuyo
