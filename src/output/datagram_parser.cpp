#include "ugvwatch/output/datagram_parser.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>

#include "ugvwatch/common/escape.hpp"

namespace ugvwatch::output {
namespace {

using nlohmann::json;

// Thrown only inside this file, from deep in a field check up to parse_datagram.
struct Rejection {
  ParseError error;
};

[[noreturn]] void reject(std::string field, std::string problem) {
  throw Rejection{{std::move(field), std::move(problem)}};
}

// Text from the datagram shown in a message: escaped, so garbage cannot mess up a terminal or a
// log line, and short (docs/reliability.md, "Logs").
std::string printable(std::string_view text) {
  return escape_bytes(text, 40);
}

// One JSON object and the path of its fields in messages ("humans[2]").
class Fields {
 public:
  Fields(const json& object, std::string prefix) : object_(object), prefix_(std::move(prefix)) {}

  [[nodiscard]] std::string path(std::string_view name) const {
    return prefix_.empty() ? std::string(name) : prefix_ + "." + std::string(name);
  }

  [[nodiscard]] const json* find(const char* name) const {
    const auto it = object_.find(name);
    return it == object_.end() ? nullptr : &*it;
  }

  [[nodiscard]] const json& required(const char* name) const {
    const json* value = find(name);
    if (value == nullptr) reject(path(name), "missing");
    return *value;
  }

  [[nodiscard]] std::string text(const char* name) const {
    const json& value = required(name);
    if (!value.is_string()) reject(path(name), "not a string");
    auto result = value.get<std::string>();
    if (result.empty()) reject(path(name), "empty");
    return result;
  }

  [[nodiscard]] std::optional<std::string> optional_text(const char* name) const {
    const json* value = find(name);
    if (value == nullptr) return std::nullopt;
    if (!value->is_string()) reject(path(name), "not a string");
    return value->get<std::string>();
  }

  [[nodiscard]] bool boolean(const char* name) const { return boolean_value(name, required(name)); }

  [[nodiscard]] std::optional<bool> optional_boolean(const char* name) const {
    const json* value = find(name);
    if (value == nullptr) return std::nullopt;
    return boolean_value(name, *value);
  }

  [[nodiscard]] std::uint64_t count(const char* name) const { return count_value(name, required(name)); }

  [[nodiscard]] std::optional<std::uint64_t> optional_count(const char* name) const {
    const json* value = find(name);
    if (value == nullptr) return std::nullopt;
    return count_value(name, *value);
  }

  [[nodiscard]] std::int64_t nanoseconds(const char* name) const {
    const json& value = required(name);
    if (!value.is_number_unsigned() || value.get<std::uint64_t>() > std::numeric_limits<std::int64_t>::max())
      reject(path(name), "not a time in ns (an integer from 0 to 2^63-1)");
    return static_cast<std::int64_t>(value.get<std::uint64_t>());
  }

  [[nodiscard]] double number(const char* name) const { return number_value(name, required(name)); }

  [[nodiscard]] std::optional<double> optional_number(const char* name) const {
    const json* value = find(name);
    if (value == nullptr) return std::nullopt;
    return number_value(name, *value);
  }

  [[nodiscard]] double non_negative(const char* name) const {
    const double value = number(name);
    if (value < 0) reject(path(name), fmt::format("{} is negative", value));
    return value;
  }

  [[nodiscard]] double probability(const char* name) const { return probability_value(name, required(name)); }

  [[nodiscard]] double probability_value(const char* name, const json& value) const {
    const double p = number_value(name, value);
    if (p < 0 || p > 1) reject(path(name), fmt::format("{} is not a probability in [0, 1]", p));
    return p;
  }

  [[nodiscard]] SensorState sensor_state(const char* name) const {
    const json& value = required(name);
    if (!value.is_string()) reject(path(name), "not a string");
    const auto& text = value.get_ref<const std::string&>();
    for (const auto state : {SensorState::ok, SensorState::stale, SensorState::down, SensorState::off})
      if (text == to_string(state)) return state;
    reject(path(name), "\"" + printable(text) + "\" is not one of ok, stale, down, off");
  }

 private:
  [[nodiscard]] bool boolean_value(const char* name, const json& value) const {
    if (!value.is_boolean()) reject(path(name), "not true or false");
    return value.get<bool>();
  }

  [[nodiscard]] std::uint64_t count_value(const char* name, const json& value) const {
    if (!value.is_number_unsigned()) reject(path(name), "not a non-negative integer");
    return value.get<std::uint64_t>();
  }

  [[nodiscard]] double number_value(const char* name, const json& value) const {
    if (!value.is_number()) reject(path(name), "not a number");
    const double number = value.get<double>();
    if (!std::isfinite(number)) reject(path(name), "not a finite number");
    return number;
  }

  const json& object_;
  std::string prefix_;
};

HumanReport parse_human(const json& value, std::size_t index) {
  const auto prefix = fmt::format("humans[{}]", index);
  if (!value.is_object()) reject(prefix, "not an object");
  const Fields f(value, prefix);
  HumanReport h;
  h.id = f.count("id");
  h.x = f.number("x");
  h.y = f.number("y");
  h.range = f.non_negative("range");
  h.bearing_deg = f.number("bearing_deg");
  if (std::abs(h.bearing_deg) > 180.0)
    reject(f.path("bearing_deg"), fmt::format("{} is outside [-180, 180]", h.bearing_deg));
  h.p_laser = f.probability("p_laser");
  const json& camera = f.required("p_camera");
  if (!camera.is_null()) h.p_camera = f.probability_value("p_camera", camera);
  h.p = f.probability("p");
  h.in_camera = f.boolean("in_camera");
  h.vx = f.optional_number("vx");
  h.vy = f.optional_number("vy");
  if (h.vx.has_value() != h.vy.has_value())
    reject(f.path(h.vx ? "vy" : "vx"), "missing (vx and vy come together)");
  return h;
}

DetectionMessage parse_detection(const Fields& f) {
  DetectionMessage m;
  m.node = f.text("node");
  m.seq = f.count("seq");
  m.stamp_ns = f.nanoseconds("stamp_ns");
  m.sent_ns = f.nanoseconds("sent_ns");
  m.fusion = f.text("fusion");
  m.alarm = f.boolean("alarm");
  const json& humans = f.required("humans");
  if (!humans.is_array()) reject("humans", "not an array");
  m.humans.reserve(humans.size());
  for (std::size_t i = 0; i < humans.size(); ++i) m.humans.push_back(parse_human(humans[i], i));
  m.truncated = f.optional_boolean("truncated").value_or(false);
  return m;
}

HeartbeatMessage parse_heartbeat(const Fields& f) {
  HeartbeatMessage m;
  m.node = f.text("node");
  m.seq = f.count("seq");
  m.sent_ns = f.nanoseconds("sent_ns");
  m.laser = f.sensor_state("laser");
  m.camera = f.sensor_state("camera");
  m.scans_hz = f.non_negative("scans_hz");
  m.frames_hz = f.non_negative("frames_hz");
  m.cycles_hz = f.non_negative("cycles_hz");
  m.dropped_scans = f.count("dropped_scans");
  m.dropped_frames = f.count("dropped_frames");
  m.latency_ms_p99 = f.non_negative("latency_ms_p99");
  m.shedding = f.optional_boolean("shedding");
  if (f.find("uptime_s") != nullptr) m.uptime_s = f.non_negative("uptime_s");
  m.send_errors = f.optional_count("send_errors");
  m.record_errors = f.optional_count("record_errors");
  if (f.find("camera_reason") != nullptr) m.camera_reason = f.text("camera_reason");
  m.laser_reason = f.optional_text("laser_reason");
  m.laser_model = f.optional_text("laser_model");
  m.laser_model_crc32 = f.optional_text("laser_model_crc32");
  if (f.find("mqtt") != nullptr) m.mqtt = f.sensor_state("mqtt");
  m.mqtt_reason = f.optional_text("mqtt_reason");
  m.mqtt_dropped = f.optional_count("mqtt_dropped");
  return m;
}

AlarmMessage parse_object(const json& root) {
  if (!root.is_object()) reject("datagram", "not a JSON object");
  const Fields f(root, "");
  const json& version = f.required("v");
  if (!version.is_number_unsigned()) reject("v", "not a version number");
  if (version.get<std::uint64_t>() != protocol_version)
    reject("v", fmt::format("version {} is not supported (this client reads version {})",
                            version.get<std::uint64_t>(), protocol_version));
  const json& type = f.required("type");
  if (!type.is_string()) reject("type", "not a string");
  const auto& name = type.get_ref<const std::string&>();
  if (name == "detection") return parse_detection(f);
  if (name == "heartbeat") return parse_heartbeat(f);
  reject("type", "\"" + printable(name) + "\" is neither \"detection\" nor \"heartbeat\"");
}

}  // namespace

Result<AlarmMessage, ParseError> parse_datagram(std::string_view datagram) {
  if (datagram.empty()) return ParseError{"datagram", "empty"};
  if (datagram.size() > max_datagram_bytes)
    return ParseError{"datagram",
                      fmt::format("{} bytes, more than the {} allowed", datagram.size(), max_datagram_bytes)};
  // JSON text never holds a raw NUL (not even in a string); it means binary data, and the JSON
  // reader would report it as a confusing end of input.
  if (const auto nul = datagram.find('\0'); nul != std::string_view::npos)
    return ParseError{"datagram", fmt::format("not JSON (a NUL byte at byte {}: binary data)", nul + 1)};
  try {
    json root;
    try {
      root = json::parse(datagram);
    } catch (const json::exception& e) {
      // what() is "[json.exception.parse_error.101] parse error at line 1, column 2: ..."; a number
      // too large for a double ends the parse too ("[json.exception.out_of_range.406] number overflow").
      std::string_view detail = e.what();
      if (const auto bracket = detail.find("] "); bracket != std::string_view::npos)
        detail.remove_prefix(bracket + 2);
      // It quotes the datagram's last token as it came.
      return ParseError{"datagram", "not JSON (" + escape_bytes(detail, 200) + ")"};
    }
    return parse_object(root);
  } catch (const Rejection& r) {
    return r.error;
  } catch (const std::exception& e) {
    // nlohmann's type errors cannot happen after the checks above; should one, it is still bad input.
    return ParseError{"datagram", std::string("not readable: ") + e.what()};
  }
}

}  // namespace ugvwatch::output
