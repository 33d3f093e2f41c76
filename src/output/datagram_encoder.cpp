#include "ugvwatch/output/datagram_encoder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>
#include <optional>

#include "json_text.hpp"

namespace ugvwatch::output {
namespace {

constexpr std::string_view closing = "]}";
constexpr std::string_view closing_truncated = R"(],"truncated":true})";

// A field's name, made into text only when there is an error to report: the checks run on every
// datagram, and a message that passes them must not allocate (docs/design.md, "Memory").
struct FieldName {
  FieldName(std::string_view field, std::optional<std::size_t> of_human = std::nullopt)  // NOLINT: implicit
      : name(field), human(of_human) {}
  FieldName(const char* field) : name(field) {}  // NOLINT: implicit, for the top-level fields
  std::string_view name;
  std::optional<std::size_t> human;  // humans[i].name
};
std::string to_text(const FieldName& f) {
  return f.human ? fmt::format("humans[{}].{}", *f.human, f.name) : std::string(f.name);
}

// The same limits the parser applies, so that nothing this encoder sends is refused by a client.
std::optional<Error> check_finite(const FieldName& field, double value) {
  if (std::isfinite(value)) return std::nullopt;
  return Error{fmt::format("{}: {} is not a finite number", to_text(field), value)};
}

std::optional<Error> check_non_negative(const FieldName& field, double value) {
  if (auto error = check_finite(field, value)) return error;
  if (value >= 0) return std::nullopt;
  return Error{fmt::format("{}: {} is negative", to_text(field), value)};
}

std::optional<Error> check_probability(const FieldName& field, double value) {
  if (std::isfinite(value) && value >= 0 && value <= 1) return std::nullopt;
  return Error{fmt::format("{}: {} is not a probability in [0, 1]", to_text(field), value)};
}

std::optional<Error> check_text(std::string_view field, std::string_view text) {
  if (text.empty()) return Error{fmt::format("{}: empty", field)};
  if (!detail::is_valid_utf8(text)) return Error{fmt::format("{}: not valid UTF-8", field)};
  return std::nullopt;
}

std::optional<Error> check_human(const HumanReport& h, std::size_t index) {
  const auto field = [index](std::string_view name) { return FieldName{name, index}; };
  if (auto e = check_finite(field("x"), h.x)) return e;
  if (auto e = check_finite(field("y"), h.y)) return e;
  if (auto e = check_non_negative(field("range"), h.range)) return e;
  if (auto e = check_finite(field("bearing_deg"), h.bearing_deg)) return e;
  if (std::abs(h.bearing_deg) > 180.0)
    return Error{fmt::format("{}: {} is outside [-180, 180]", to_text(field("bearing_deg")), h.bearing_deg)};
  if (auto e = check_probability(field("p_laser"), h.p_laser)) return e;
  if (h.p_camera)
    if (auto e = check_probability(field("p_camera"), *h.p_camera)) return e;
  if (auto e = check_probability(field("p"), h.p)) return e;
  if (h.vx.has_value() != h.vy.has_value())
    return Error{fmt::format("humans[{}]: vx and vy come together (one is missing)", index)};
  if (h.vx)
    if (auto e = check_finite(field("vx"), *h.vx)) return e;
  if (h.vy)
    if (auto e = check_finite(field("vy"), *h.vy)) return e;
  return std::nullopt;
}

void append_human(std::string& out, const HumanReport& h) {
  fmt::format_to(std::back_inserter(out), R"({{"id":{},"x":)", h.id);
  detail::append_fixed(out, h.x, 2);
  out += R"(,"y":)";
  detail::append_fixed(out, h.y, 2);
  out += R"(,"range":)";
  detail::append_fixed(out, h.range, 2);
  out += R"(,"bearing_deg":)";
  detail::append_fixed(out, h.bearing_deg, 1);
  out += R"(,"p_laser":)";
  detail::append_fixed(out, h.p_laser, 3);
  out += R"(,"p_camera":)";
  if (h.p_camera)
    detail::append_fixed(out, *h.p_camera, 3);
  else
    out += "null";
  out += R"(,"p":)";
  detail::append_fixed(out, h.p, 3);
  out += h.in_camera ? R"(,"in_camera":true)" : R"(,"in_camera":false)";
  if (h.vx && h.vy) {
    out += R"(,"vx":)";
    detail::append_fixed(out, *h.vx, 2);
    out += R"(,"vy":)";
    detail::append_fixed(out, *h.vy, 2);
  }
  out.push_back('}');
}

}  // namespace

DatagramEncoder::DatagramEncoder() {
  // Room for a full datagram plus one human being tried, so that the limit check never reallocates.
  text_.reserve(max_datagram_bytes + 512);
  human_.reserve(512);
  order_.reserve(64);
}

Result<std::string_view> DatagramEncoder::encode(const DetectionMessage& message) {
  humans_left_out_ = 0;
  if (auto e = check_text("node", message.node)) return *e;
  if (auto e = check_text("fusion", message.fusion)) return *e;
  for (std::size_t i = 0; i < message.humans.size(); ++i)
    if (auto e = check_human(message.humans[i], i)) return *e;

  text_.clear();
  fmt::format_to(std::back_inserter(text_), R"({{"v":{},"type":"detection","node":)", protocol_version);
  detail::append_json_string(text_, message.node);
  fmt::format_to(std::back_inserter(text_), R"(,"seq":{},"stamp_ns":{},"sent_ns":{},"fusion":)", message.seq,
                 message.stamp_ns, message.sent_ns);
  detail::append_json_string(text_, message.fusion);
  text_ += message.alarm ? R"(,"alarm":true,"humans":[)" : R"(,"alarm":false,"humans":[)";
  if (text_.size() + closing_truncated.size() > max_datagram_bytes)
    return Error{fmt::format("node: a detection datagram without humans already takes {} bytes, more than {}",
                             text_.size() + closing.size(), max_datagram_bytes)};

  // Nearest first, so that a datagram cut at the limit keeps the humans closest to the vehicle;
  // equal ranges in report order. (std::sort with the index as tie-break: std::stable_sort would
  // allocate its buffer on every datagram.)
  order_.resize(message.humans.size());
  std::iota(order_.begin(), order_.end(), std::size_t{0});
  std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
    const auto ra = message.humans[a].range;
    const auto rb = message.humans[b].range;
    return ra < rb || (!(rb < ra) && a < b);
  });

  bool truncated = message.truncated;
  for (std::size_t k = 0; k < order_.size(); ++k) {
    human_.clear();
    if (k > 0) human_.push_back(',');
    append_human(human_, message.humans[order_[k]]);
    const bool last = k + 1 == order_.size();
    // A human that is not the last must leave room for the truncation marker, in case the next
    // one does not fit; the last one only needs the plain closing (unless already truncated).
    const auto tail = (last && !truncated) ? closing.size() : closing_truncated.size();
    if (text_.size() + human_.size() + tail > max_datagram_bytes) {
      humans_left_out_ = order_.size() - k;
      truncated = true;
      break;
    }
    text_ += human_;
  }
  text_ += truncated ? closing_truncated : closing;
  return std::string_view(text_);
}

Result<std::string_view> DatagramEncoder::encode(const HeartbeatMessage& message) {
  humans_left_out_ = 0;
  if (auto e = check_text("node", message.node)) return *e;
  if (auto e = check_non_negative("scans_hz", message.scans_hz)) return *e;
  if (auto e = check_non_negative("frames_hz", message.frames_hz)) return *e;
  if (auto e = check_non_negative("cycles_hz", message.cycles_hz)) return *e;
  if (auto e = check_non_negative("latency_ms_p99", message.latency_ms_p99)) return *e;
  if (message.uptime_s)
    if (auto e = check_non_negative("uptime_s", *message.uptime_s)) return *e;
  if (message.camera_reason)
    if (auto e = check_text("camera_reason", *message.camera_reason)) return *e;

  text_.clear();
  fmt::format_to(std::back_inserter(text_), R"({{"v":{},"type":"heartbeat","node":)", protocol_version);
  detail::append_json_string(text_, message.node);
  fmt::format_to(std::back_inserter(text_),
                 R"(,"seq":{},"sent_ns":{},"laser":"{}","camera":"{}","scans_hz":)", message.seq,
                 message.sent_ns, to_string(message.laser), to_string(message.camera));
  detail::append_fixed(text_, message.scans_hz, 1);
  text_ += R"(,"frames_hz":)";
  detail::append_fixed(text_, message.frames_hz, 1);
  text_ += R"(,"cycles_hz":)";
  detail::append_fixed(text_, message.cycles_hz, 1);
  fmt::format_to(std::back_inserter(text_), R"(,"dropped_scans":{},"dropped_frames":{},"latency_ms_p99":)",
                 message.dropped_scans, message.dropped_frames);
  detail::append_fixed(text_, message.latency_ms_p99, 2);
  if (message.shedding) text_ += *message.shedding ? R"(,"shedding":true)" : R"(,"shedding":false)";
  if (message.uptime_s) {
    text_ += R"(,"uptime_s":)";
    detail::append_fixed(text_, *message.uptime_s, 1);
  }
  if (message.send_errors)
    fmt::format_to(std::back_inserter(text_), R"(,"send_errors":{})", *message.send_errors);
  if (message.record_errors)
    fmt::format_to(std::back_inserter(text_), R"(,"record_errors":{})", *message.record_errors);
  if (message.camera_reason) {
    text_ += R"(,"camera_reason":)";
    detail::append_json_string(text_, *message.camera_reason);
  }
  const auto text_field = [&](std::string_view name, const std::optional<std::string>& value) {
    if (!value) return;
    fmt::format_to(std::back_inserter(text_), R"(,"{}":)", name);
    detail::append_json_string(text_, *value);
  };
  text_field("laser_reason", message.laser_reason);
  text_field("laser_model", message.laser_model);
  text_field("laser_model_crc32", message.laser_model_crc32);
  if (message.mqtt) fmt::format_to(std::back_inserter(text_), R"(,"mqtt":"{}")", to_string(*message.mqtt));
  text_field("mqtt_reason", message.mqtt_reason);
  if (message.mqtt_dropped)
    fmt::format_to(std::back_inserter(text_), R"(,"mqtt_dropped":{})", *message.mqtt_dropped);
  text_.push_back('}');
  if (text_.size() > max_datagram_bytes)
    return Error{fmt::format("heartbeat: {} bytes, more than {} (a number is too large to write)",
                             text_.size(), max_datagram_bytes)};
  return std::string_view(text_);
}

}  // namespace ugvwatch::output
