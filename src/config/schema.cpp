#include "schema.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>

#include "enum_names.hpp"
#include "toml_text.hpp"

namespace ugvwatch::config::detail {
namespace {

template <class T>
struct Codec {
  // Returns false after reporting why the node cannot be stored.
  std::function<bool(const toml::node&, T&, const Reporter&)> read;
  std::function<std::string(const T&)> write;
};

struct Range {
  double lo;
  double hi;
  bool lo_open = false;
  bool hi_open = false;

  [[nodiscard]] bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  [[nodiscard]] std::string text() const {
    return std::string(lo_open ? "(" : "[") + plain_number(lo) + ", " + plain_number(hi) +
           (hi_open ? ")" : "]");
  }
};

constexpr Range closed(double lo, double hi) {
  return {lo, hi, false, false};
}
constexpr Range above(double lo, double hi) {
  return {lo, hi, true, false};
}  // (lo, hi]
constexpr Range between(double lo, double hi) {
  return {lo, hi, true, true};
}  // (lo, hi)

bool read_number(const toml::node& node, double& out, const Reporter& report) {
  if (const auto* f = node.as_floating_point()) {
    out = f->get();
  } else if (const auto* i = node.as_integer()) {
    out = static_cast<double>(i->get());
  } else {
    report(node, "expected a number, got " + describe(node));
    return false;
  }
  if (!std::isfinite(out)) {
    report(node, plain_number(out) + " is not a finite number");
    return false;
  }
  return true;
}

bool read_number_in(const toml::node& node, double& out, Range range, const Reporter& report) {
  double value = 0.0;
  if (!read_number(node, value, report)) return false;
  if (!range.contains(value)) {
    report(node, plain_number(value) + " is not in the range " + range.text());
    return false;
  }
  out = value;
  return true;
}

bool read_integer_in(const toml::node& node, int& out, int lo, int hi, const Reporter& report) {
  const auto* integer = node.as_integer();
  if (integer == nullptr) {
    report(node, "expected an integer, got " + describe(node));
    return false;
  }
  const auto value = integer->get();
  if (value < lo || value > hi) {
    report(node, toml_integer(value) + " is not in the range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
    return false;
  }
  out = static_cast<int>(value);
  return true;
}

Codec<double> number(Range range) {
  return {[range](const toml::node& node, double& out, const Reporter& report) {
            return read_number_in(node, out, range, report);
          },
          [](const double& value) { return toml_float(value); }};
}

Codec<int> integer(int lo, int hi) {
  return {[lo, hi](const toml::node& node, int& out, const Reporter& report) {
            return read_integer_in(node, out, lo, hi, report);
          },
          [](const int& value) { return toml_integer(value); }};
}

Codec<bool> boolean() {
  return {[](const toml::node& node, bool& out, const Reporter& report) {
            const auto* value = node.as_boolean();
            if (value == nullptr) {
              report(node, "expected true or false, got " + describe(node));
              return false;
            }
            out = value->get();
            return true;
          },
          [](const bool& value) { return toml_bool(value); }};
}

// `check` returns what is wrong with the text, or "" when it is acceptable.
Codec<std::string> text(std::function<std::string(const std::string&)> check) {
  return {[check = std::move(check)](const toml::node& node, std::string& out, const Reporter& report) {
            const auto* value = node.as_string();
            if (value == nullptr) {
              report(node, "expected a string, got " + describe(node));
              return false;
            }
            if (auto problem = check(value->get()); !problem.empty()) {
              report(node, std::move(problem));
              return false;
            }
            out = value->get();
            return true;
          },
          [](const std::string& value) { return toml_string(value); }};
}

std::string any_text(const std::string& text) {
  const bool has_control =
      std::any_of(text.begin(), text.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; });
  return has_control ? toml_string(text) + " contains a control character" : "";
}

std::string non_empty_text(const std::string& text) {
  if (text.empty()) return "must not be empty";
  return any_text(text);
}

std::string quoted_list(std::span<const std::string_view> names) {
  std::string list;
  for (const auto name : names) list += (list.empty() ? "\"" : ", \"") + std::string(name) + "\"";
  return list;
}

template <class E>
Codec<E> choice() {
  return {[](const toml::node& node, E& out, const Reporter& report) {
            const auto* value = node.as_string();
            if (value == nullptr) {
              report(node, "expected one of " + enum_name_list<E>() + ", got " + describe(node));
              return false;
            }
            const auto parsed = enum_from_name<E>(value->get());
            if (!parsed) {
              report(node, toml_string(value->get()) + " is not one of " + enum_name_list<E>());
              return false;
            }
            out = *parsed;
            return true;
          },
          [](const E& value) { return toml_string(enum_name(value)); }};
}

template <class T, std::size_t N, class ReadElement, class WriteElement>
Codec<std::array<T, N>> fixed_array(std::string layout, ReadElement read_element,
                                    WriteElement write_element) {
  return {[layout, read_element](const toml::node& node, std::array<T, N>& out, const Reporter& report) {
            const auto* array = node.as_array();
            if (array == nullptr) {
              report(node, "expected an array of " + std::to_string(N) + " numbers " + layout + ", got " +
                               describe(node));
              return false;
            }
            if (array->size() != N) {
              report(node, "expected " + std::to_string(N) + " numbers " + layout + ", got " +
                               std::to_string(array->size()));
              return false;
            }
            std::array<T, N> values{};
            bool ok = true;
            for (std::size_t i = 0; i < N; ++i)
              ok = read_element((*array)[i], values[i], report.sub("[" + std::to_string(i) + "]")) && ok;
            if (ok) out = values;
            return ok;
          },
          [write_element](const std::array<T, N>& values) {
            std::string text = "[";
            for (std::size_t i = 0; i < N; ++i) text += (i == 0 ? "" : ", ") + write_element(values[i]);
            return text + "]";
          }};
}

template <std::size_t N>
Codec<std::array<double, N>> numbers(Range range, std::string layout) {
  return fixed_array<double, N>(
      std::move(layout),
      [range](const toml::node& node, double& out, const Reporter& report) {
        return read_number_in(node, out, range, report);
      },
      [](double value) { return toml_float(value); });
}

template <std::size_t N>
Codec<std::array<int, N>> integers(int lo, int hi, std::string layout) {
  return fixed_array<int, N>(
      std::move(layout),
      [lo, hi](const toml::node& node, int& out, const Reporter& report) {
        return read_integer_in(node, out, lo, hi, report);
      },
      [](int value) { return toml_integer(value); });
}

// A rotation matrix: orthonormal within 1e-6 and right-handed (determinant +1, not a reflection).
Codec<std::array<double, 9>> rotation_matrix() {
  // Element bounds only keep the arithmetic finite; orthonormality is the real test.
  auto elements = numbers<9>(closed(-1e9, 1e9), "(3x3, row-major)");
  return {
      [elements_read = elements.read](const toml::node& node, std::array<double, 9>& out,
                                      const Reporter& report) {
        std::array<double, 9> r{};
        if (!elements_read(node, r, report)) return false;
        double worst = 0.0;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) {
            double dot = 0.0;  // (R^T R)_ij: columns i and j
            for (int k = 0; k < 3; ++k) dot += r[3 * k + i] * r[3 * k + j];
            worst = std::max(worst, std::abs(dot - (i == j ? 1.0 : 0.0)));
          }
        constexpr double tolerance = 1e-6;
        if (worst > tolerance) {
          std::array<char, 32> worst_text{};  // 3 digits: the size of the error matters, not its last bits
          std::snprintf(worst_text.data(), worst_text.size(), "%.3g", worst);
          report(node, "not orthonormal: the largest element of |R^T R - I| is " +
                           std::string(worst_text.data()) + " (at most 1e-06 allowed)");
          return false;
        }
        const double det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
                           r[2] * (r[3] * r[7] - r[4] * r[6]);
        if (det < 0.0) {
          report(node, "determinant is -1: a reflection, not a rotation (check the sign of one axis)");
          return false;
        }
        out = r;
        return true;
      },
      elements.write};
}

// "auto" or a number in `range`.
Codec<std::optional<double>> auto_or_number(Range range) {
  return {[range](const toml::node& node, std::optional<double>& out, const Reporter& report) {
            if (const auto* s = node.as_string()) {
              if (s->get() != "auto") {
                report(node, toml_string(s->get()) + " is neither \"auto\" nor a number");
                return false;
              }
              out.reset();
              return true;
            }
            double value = 0.0;
            if (!node.is_number()) {
              report(node, "expected \"auto\" or a number, got " + describe(node));
              return false;
            }
            if (!read_number_in(node, value, range, report)) return false;
            out = value;
            return true;
          },
          [](const std::optional<double>& value) {
            return value ? toml_float(*value) : std::string("\"auto\"");
          }};
}

// A number, or absent (then the setting has a computed default).
Codec<std::optional<double>> optional_number(Range range) {
  return {[range](const toml::node& node, std::optional<double>& out, const Reporter& report) {
            double value = 0.0;
            if (!read_number_in(node, value, range, report)) return false;
            out = value;
            return true;
          },
          [](const std::optional<double>& value) { return value ? toml_float(*value) : std::string(); }};
}

// [[min_bearing_deg, max_bearing_deg, max_range_m], ...]: where the vehicle's own body is.
Codec<std::vector<std::array<double, 3>>> mask_regions() {
  auto element = numbers<3>(closed(-1e9, 1e9), "[min_bearing_deg, max_bearing_deg, max_range_m]");
  return {[read_element = element.read](const toml::node& node, std::vector<std::array<double, 3>>& out,
                                        const Reporter& report) {
            const auto* array = node.as_array();
            if (array == nullptr) {
              report(node, "expected an array of [min_bearing_deg, max_bearing_deg, max_range_m], got " +
                               describe(node));
              return false;
            }
            std::vector<std::array<double, 3>> regions;
            bool ok = true;
            for (std::size_t i = 0; i < array->size(); ++i) {
              const auto& item = (*array)[i];
              const auto item_report = report.sub("[" + std::to_string(i) + "]");
              std::array<double, 3> r{};
              if (!read_element(item, r, item_report)) {
                ok = false;
                continue;
              }
              if (!(r[0] >= -180.0 && r[1] <= 180.0 && r[0] < r[1])) {
                item_report(item, "bearings must satisfy -180 <= min < max <= 180 (degrees, 0 ahead, positive left)");
                ok = false;
              } else if (!(r[2] > 0.0 && r[2] <= 100.0)) {
                item_report(item, "max_range_m must be in (0, 100]");
                ok = false;
              }
              regions.push_back(r);
            }
            if (ok) out = std::move(regions);
            return ok;
          },
          [](const std::vector<std::array<double, 3>>& regions) {
            std::string text = "[";
            for (std::size_t i = 0; i < regions.size(); ++i) {
              text += (i == 0 ? "[" : ", [") + toml_float(regions[i][0]) + ", " + toml_float(regions[i][1]) + ", " +
                      toml_float(regions[i][2]) + "]";
            }
            return text + "]";
          }};
}

// An integer in [lo, hi], or absent (then the setting's value comes from elsewhere).
Codec<std::optional<int>> optional_integer(int lo, int hi) {
  return {[lo, hi](const toml::node& node, std::optional<int>& out, const Reporter& report) {
            int value = 0;
            if (!read_integer_in(node, value, lo, hi, report)) return false;
            out = value;
            return true;
          },
          [](const std::optional<int>& value) { return value ? toml_integer(*value) : std::string(); }};
}

// A text, or absent (then the setting has a computed default).
Codec<std::optional<std::string>> optional_text(std::function<std::string(const std::string&)> check) {
  auto plain = text(std::move(check));
  return {[read = plain.read](const toml::node& node, std::optional<std::string>& out, const Reporter& report) {
            std::string value;
            if (!read(node, value, report)) return false;
            out = std::move(value);
            return true;
          },
          [](const std::optional<std::string>& value) { return value ? toml_string(*value) : std::string(); }};
}

Codec<LaserAddress> laser_address() {
  return {[](const toml::node& node, LaserAddress& out, const Reporter& report) {
            const auto* s = node.as_string();
            if (s == nullptr) {
              report(node, "expected a string \"tcp://HOST:PORT\" or \"serial:///dev/DEVICE\", got " + describe(node));
              return false;
            }
            auto parsed = parse_laser_address(s->get());
            if (!parsed) {
              report(node, parsed.errors().front().message);
              return false;
            }
            out = std::move(parsed).value();
            return true;
          },
          [](const LaserAddress& value) { return toml_string(value.to_string()); }};
}

// A serial line speed the kernel's termios can set (the RS-232 URG models' rates among them).
Codec<int> baud_rate() {
  return {[](const toml::node& node, int& out, const Reporter& report) {
            int value = 0;
            if (!read_integer_in(node, value, 1, 4000000, report)) return false;
            constexpr std::array<int, 12> rates{9600,   19200,  38400,  57600,  115200,  230400,
                                                460800, 500000, 576000, 921600, 1000000, 2000000};
            if (std::find(rates.begin(), rates.end(), value) == rates.end()) {
              std::string list;
              for (const auto r : rates) list += (list.empty() ? "" : ", ") + std::to_string(r);
              report(node, toml_integer(value) + " is not a serial line speed (" + list + ")");
              return false;
            }
            out = value;
            return true;
          },
          [](const int& value) { return toml_integer(value); }};
}

Codec<std::vector<UdpDestination>> destinations() {
  return {[](const toml::node& node, std::vector<UdpDestination>& out, const Reporter& report) {
            const auto* array = node.as_array();
            if (array == nullptr) {
              report(node, "expected an array of \"HOST:PORT\" strings, got " + describe(node));
              return false;
            }
            if (array->empty()) {
              report(node, "at least one destination is needed (alarms would go nowhere)");
              return false;
            }
            std::vector<UdpDestination> parsed_all;
            bool ok = true;
            for (std::size_t i = 0; i < array->size(); ++i) {
              const auto& element = (*array)[i];
              const auto element_report = report.sub("[" + std::to_string(i) + "]");
              const auto* s = element.as_string();
              if (s == nullptr) {
                element_report(element, "expected a string \"HOST:PORT\", got " + describe(element));
                ok = false;
                continue;
              }
              auto parsed = parse_udp_destination(s->get());
              if (!parsed) {
                element_report(element, parsed.errors().front().message);
                ok = false;
                continue;
              }
              if (std::find(parsed_all.begin(), parsed_all.end(), parsed.value()) != parsed_all.end()) {
                element_report(element, toml_string(s->get()) + " is listed twice");
                ok = false;
                continue;
              }
              parsed_all.push_back(std::move(parsed).value());
            }
            if (ok) out = std::move(parsed_all);
            return ok;
          },
          [](const std::vector<UdpDestination>& values) {
            std::string text = "[";
            for (std::size_t i = 0; i < values.size(); ++i)
              text += (i == 0 ? "" : ", ") + toml_string(values[i].to_string());
            return text + "]";
          }};
}

Codec<AlarmZone> alarm_zone() {
  return {[](const toml::node& node, AlarmZone& out, const Reporter& report) {
            const auto* table = node.as_table();
            if (table == nullptr) {
              report(node, "expected a table { x_min = ..., x_max = ..., y_min = ..., y_max = ... }, got " +
                               describe(node));
              return false;
            }
            static constexpr std::array<std::string_view, 4> names{"x_min", "x_max", "y_min", "y_max"};
            AlarmZone zone = out;
            std::array<double*, 4> members{&zone.x_min, &zone.x_max, &zone.y_min, &zone.y_max};
            bool ok = true;
            for (const auto& [key, value] : *table) {
              const auto found = std::find(names.begin(), names.end(), key.str());
              const auto member_report = report.sub("." + std::string(key.str()));
              if (found == names.end()) {
                member_report(value, unknown_key_message(key.str(), names, report.key() + "."));
                ok = false;
                continue;
              }
              ok = read_number_in(value, *members[found - names.begin()], closed(-1000.0, 1000.0),
                                  member_report) &&
                   ok;
            }
            if (!ok) return false;
            if (!(zone.x_min < zone.x_max) || !(zone.y_min < zone.y_max)) {
              report(node, "empty zone: need x_min < x_max and y_min < y_max, got x " +
                               plain_number(zone.x_min) + ".." + plain_number(zone.x_max) + ", y " +
                               plain_number(zone.y_min) + ".." + plain_number(zone.y_max));
              return false;
            }
            out = zone;
            return true;
          },
          [](const AlarmZone& zone) {
            return "{ x_min = " + toml_float(zone.x_min) + ", x_max = " + toml_float(zone.x_max) +
                   ", y_min = " + toml_float(zone.y_min) + ", y_max = " + toml_float(zone.y_max) + " }";
          }};
}

std::string node_name_check(const std::string& name) {
  const bool valid = !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  });
  if (valid) return "";
  return toml_string(name) + " is not a node name: 1 to 64 letters, digits, '.', '_' or '-'";
}

std::string log_level_check(const std::string& level) {
  static constexpr std::array<std::string_view, 7> levels{"trace", "debug",    "info", "warning",
                                                          "error", "critical", "off"};
  if (std::find(levels.begin(), levels.end(), level) != levels.end()) return "";
  return toml_string(level) + " is not one of " + quoted_list(levels);
}

std::string interface_check(const std::string& name) {
  if (name.empty()) return "";
  const bool numeric =
      std::all_of(name.begin(), name.end(), [](char c) { return (c >= '0' && c <= '9') || c == '.'; });
  if (numeric) {
    std::array<unsigned char, 4> bytes{};
    return inet_pton(AF_INET, name.c_str(), bytes.data()) == 1
               ? ""
               : toml_string(name) + " is not a valid IPv4 address";
  }
  // Linux interface names: at most IFNAMSIZ - 1 = 15 bytes, no '/', no white space.
  const bool valid = name.size() <= 15 && std::none_of(name.begin(), name.end(), [](char c) {
                       return c == '/' || c == ':' || static_cast<unsigned char>(c) <= 0x20;
                     });
  return valid
             ? ""
             : toml_string(name) + " is neither an interface name (up to 15 characters) nor an IPv4 address";
}

template <class S, class T>
Setting make(std::string_view section, std::string_view name, ReloadScope scope, S Config::*group,
             T S::*member, Codec<T> codec) {
  auto write = [group, member, write_value = codec.write](const Config& config) {
    return write_value(config.*group.*member);
  };
  return Setting{section,
                 name,
                 scope,
                 [group, member, read_value = codec.read](const toml::node& node, Config& config,
                                                          const Reporter& report) {
                   T value = config.*group.*member;
                   if (read_value(node, value, report)) config.*group.*member = std::move(value);
                 },
                 write,
                 write};
}

// For a setting whose absence has a meaning that no value of its own states.
void unset_means(Setting& setting, std::string meaning) {
  setting.effective = [write = setting.write, meaning = std::move(meaning)](const Config& config) {
    auto value = write(config);
    return value.empty() ? meaning : value;
  };
}

std::vector<Setting> build_settings() {
  using R = ReloadScope;
  std::vector<Setting> s;
  // [node]
  s.push_back(make("node", "name", R::output, &Config::node, &NodeSettings::name, text(node_name_check)));
  s.push_back(
      make("node", "log_level", R::live, &Config::node, &NodeSettings::log_level, text(log_level_check)));
  // [laser]
  const auto laser = [&s](std::string_view name, auto member, auto codec) {
    s.push_back(make("laser", name, R::laser_driver, &Config::laser, member, std::move(codec)));
  };
  laser("address", &LaserSettings::address, laser_address());
  laser("baud", &LaserSettings::baud, baud_rate());
  laser("intensities", &LaserSettings::intensities, boolean());
  laser("connect_timeout_ms", &LaserSettings::connect_timeout_ms, integer(1, 600000));
  laser("reply_timeout_ms", &LaserSettings::reply_timeout_ms, integer(1, 600000));
  laser("stale_timeout_ms", &LaserSettings::stale_timeout_ms, integer(1, 600000));
  laser("stall_timeout_ms", &LaserSettings::stall_timeout_ms, integer(50, 600000));
  laser("reconnect_backoff_min_ms", &LaserSettings::reconnect_backoff_min_ms, integer(1, 600000));
  laser("reconnect_backoff_max_ms", &LaserSettings::reconnect_backoff_max_ms, integer(1, 600000));
  laser("first_step", &LaserSettings::first_step, optional_integer(0, 9999));
  unset_means(s.back(), "the sensor's first step (AMIN of its PP reply)");
  laser("last_step", &LaserSettings::last_step, optional_integer(0, 9999));
  unset_means(s.back(), "the sensor's last step (AMAX of its PP reply)");
  laser("cluster", &LaserSettings::cluster, integer(1, 99));
  laser("skip_scans", &LaserSettings::skip_scans, integer(0, 9));
  // [camera]
  const auto camera = [&s](std::string_view name, auto member, auto codec) {
    s.push_back(make("camera", name, R::camera_driver, &Config::camera, member, std::move(codec)));
  };
  camera("backend", &CameraSettings::backend, choice<CameraBackend>());
  camera("id", &CameraSettings::id, text(any_text));
  camera("width", &CameraSettings::width, integer(1, 65535));
  camera("height", &CameraSettings::height, integer(1, 65535));
  camera("fps", &CameraSettings::fps, number(above(0.0, 1000.0)));
  camera("pixel_format", &CameraSettings::pixel_format, choice<PixelFormat>());
  camera("exposure", &CameraSettings::exposure_us, auto_or_number(above(0.0, 10'000'000.0)));
  camera("gain", &CameraSettings::gain_db, auto_or_number(closed(0.0, 100.0)));
  camera("stale_timeout_ms", &CameraSettings::stale_timeout_ms, integer(1, 600000));
  // [calibration]
  const auto calibration = [&s](std::string_view name, auto member, auto codec) {
    s.push_back(make("calibration", name, R::detectors, &Config::calibration, member, std::move(codec)));
  };
  calibration("fx", &CalibrationSettings::fx, number(above(0.0, 1e6)));
  calibration("fy", &CalibrationSettings::fy, number(above(0.0, 1e6)));
  calibration("cx", &CalibrationSettings::cx, number(closed(0.0, 65535.0)));
  calibration("cy", &CalibrationSettings::cy, number(closed(0.0, 65535.0)));
  calibration("k1", &CalibrationSettings::k1, number(closed(-1000.0, 1000.0)));
  calibration("k2", &CalibrationSettings::k2, number(closed(-1000.0, 1000.0)));
  calibration("k3", &CalibrationSettings::k3, number(closed(-1000.0, 1000.0)));
  calibration("p1", &CalibrationSettings::p1, number(closed(-1000.0, 1000.0)));
  calibration("p2", &CalibrationSettings::p2, number(closed(-1000.0, 1000.0)));
  calibration("rotation", &CalibrationSettings::rotation, rotation_matrix());
  calibration("translation", &CalibrationSettings::translation,
              numbers<3>(closed(-10.0, 10.0), "[x, y, z] (m)"));
  calibration("mount_height", &CalibrationSettings::mount_height, number(above(0.0, 10.0)));
  // [segmentation]
  const auto segmentation = [&s](std::string_view name, auto member, auto codec) {
    s.push_back(make("segmentation", name, R::detectors, &Config::segmentation, member, std::move(codec)));
  };
  segmentation("jump_distance", &SegmentationSettings::jump_distance, number(above(0.0, 10.0)));
  segmentation("merge_distance", &SegmentationSettings::merge_distance, number(closed(0.0, 10.0)));
  segmentation("merge_lookahead", &SegmentationSettings::merge_lookahead, integer(0, 10000));
  segmentation("min_points", &SegmentationSettings::min_points, integer(1, 10000));
  segmentation("max_range", &SegmentationSettings::max_range, number(above(0.0, 100.0)));
  segmentation("remove_mixed_pixels", &SegmentationSettings::remove_mixed_pixels, boolean());
  segmentation("mixed_pixel_spacing_factor", &SegmentationSettings::mixed_pixel_spacing_factor,
               number(closed(0.0, 100.0)));
  segmentation("mixed_pixel_noise", &SegmentationSettings::mixed_pixel_noise, number(closed(0.0, 10.0)));
  segmentation("vehicle_mask", &SegmentationSettings::vehicle_mask, mask_regions());
  // [laser_model]
  s.push_back(make("laser_model", "path", R::detectors, &Config::laser_model, &LaserModelSettings::path,
                   optional_text(non_empty_text)));
  unset_means(s.back(), "the installed model: share/ugvwatch/laser-ensemble.txt beside the executable's bin/, "
                         "then the install prefix (docs/configuration.md)");
  s.push_back(make("laser_model", "threshold", R::live, &Config::laser_model, &LaserModelSettings::threshold,
                   number(closed(0.0, 1.0))));
  s.push_back(make("laser_model", "keep_threshold", R::live, &Config::laser_model,
                   &LaserModelSettings::keep_threshold, number(closed(0.0, 1.0))));
  s.push_back(make("laser_model", "keep_radius", R::live, &Config::laser_model, &LaserModelSettings::keep_radius,
                   number(above(0.0, 10.0))));
  s.push_back(make("laser_model", "keep_seconds", R::live, &Config::laser_model,
                   &LaserModelSettings::keep_seconds, number(above(0.0, 2.0))));
  // Training settings: the daemon reads the model file, so a change has no effect on it.
  s.push_back(make("laser_model", "rounds", R::live, &Config::laser_model, &LaserModelSettings::rounds,
                   integer(1, 10000)));
  s.push_back(make("laser_model", "feature_set", R::live, &Config::laser_model,
                   &LaserModelSettings::feature_set, choice<LaserFeatureSet>()));
  // [vision]
  const auto vision = [&s](std::string_view name, auto member, auto codec) {
    s.push_back(make("vision", name, R::detectors, &Config::vision, member, std::move(codec)));
  };
  vision("enabled", &VisionSettings::enabled, boolean());
  vision("method", &VisionSettings::method, choice<RoiMethod>());
  vision("model", &VisionSettings::model, text(non_empty_text));
  vision("fixed_roi", &VisionSettings::fixed_roi, numbers<2>(above(0.0, 20.0), "[height, width] (m)"));
  vision("roi", &VisionSettings::roi, numbers<2>(above(0.0, 20.0), "[height, width] (m)"));
  vision("min_window", &VisionSettings::min_window, numbers<2>(above(0.0, 20.0), "[height, width] (m)"));
  vision("window_px", &VisionSettings::window_px, integers<2>(16, 1024, "[height, width] (px)"));
  vision("stride_px", &VisionSettings::stride_px, integer(8, 256));
  vision("scale_factor", &VisionSettings::scale_factor, number(above(1.0, 4.0)));
  vision("true_negative_rate", &VisionSettings::true_negative_rate, number(between(0.0, 1.0)));
  vision("probability_threshold", &VisionSettings::probability_threshold, number(between(0.0, 1.0)));
  vision("svm_platt_a", &VisionSettings::svm_platt_a, number(closed(-1000.0, 1000.0)));
  vision("svm_platt_b", &VisionSettings::svm_platt_b, number(closed(-1000.0, 1000.0)));
  vision("max_range", &VisionSettings::max_range, number(above(0.0, 100.0)));
  // [fusion]
  s.push_back(make("fusion", "rule", R::live, &Config::fusion, &FusionSettings::rule, choice<FusionRule>()));
  s.push_back(make("fusion", "threshold", R::live, &Config::fusion, &FusionSettings::threshold,
                   number(closed(0.0, 1.0))));
  // [tracking]: a change restarts the tracker (tracks and their ids start afresh).
  const auto tracking = [&s](std::string_view name, auto member, auto codec) {
    s.push_back(make("tracking", name, R::detectors, &Config::tracking, member, std::move(codec)));
  };
  tracking("enabled", &TrackingSettings::enabled, boolean());
  tracking("gate_distance", &TrackingSettings::gate_distance, number(above(0.0, 10.0)));
  tracking("confirm_hits", &TrackingSettings::confirm_hits, integer(1, 100));
  tracking("delete_misses", &TrackingSettings::delete_misses, integer(1, 10000));
  tracking("process_noise", &TrackingSettings::process_noise, number(above(0.0, 100.0)));
  tracking("measurement_noise", &TrackingSettings::measurement_noise, number(above(0.0, 10.0)));
  tracking("odometry", &TrackingSettings::odometry, text([](const std::string& value) -> std::string {
             if (value.empty()) return "";
             auto parsed = parse_udp_destination(value);
             if (!parsed) return parsed.errors().front().message;
             if (parsed.value().endpoint.kind == HostKind::name)
               return "\"" + value + "\": the odometry input binds to an address, not a host name (e.g. \"127.0.0.1:5601\")";
             if (parsed.value().delivery != Delivery::unicast)
               return "\"" + value + "\": the odometry input binds to a unicast address (e.g. \"127.0.0.1:5601\")";
             return "";
           }));
  // [alarm]
  s.push_back(
      make("alarm", "destinations", R::output, &Config::alarm, &AlarmSettings::destinations, destinations()));
  s.push_back(make("alarm", "send_empty", R::live, &Config::alarm, &AlarmSettings::send_empty, boolean()));
  s.push_back(make("alarm", "heartbeat_hz", R::live, &Config::alarm, &AlarmSettings::heartbeat_hz,
                   number(closed(0.1, 100.0))));
  s.push_back(make("alarm", "multicast_ttl", R::output, &Config::alarm, &AlarmSettings::multicast_ttl,
                   integer(0, 255)));
  s.push_back(make("alarm", "multicast_interface", R::output, &Config::alarm,
                   &AlarmSettings::multicast_interface, text(interface_check)));
  s.push_back(make("alarm", "zone", R::live, &Config::alarm, &AlarmSettings::zone, alarm_zone()));
  s.push_back(make("alarm", "confirm_hits", R::live, &Config::alarm, &AlarmSettings::confirm_hits, integer(1, 100)));
  s.push_back(make("alarm", "confirm_scans", R::live, &Config::alarm, &AlarmSettings::confirm_scans, integer(1, 100)));
  s.push_back(make("alarm", "confirm_radius", R::live, &Config::alarm, &AlarmSettings::confirm_radius,
                   number(above(0.0, 10.0))));
  // [mqtt]: a change restarts the MQTT client alone (docs/mqtt.md).
  const auto mqtt = [&s](std::string_view name, auto member, auto codec) {
    s.push_back(make("mqtt", name, R::mqtt_client, &Config::mqtt, member, std::move(codec)));
  };
  mqtt("url", &MqttSettings::url, text([](const std::string& value) -> std::string {
         if (value.empty()) return "";
         auto parsed = parse_broker_url(value);
         return parsed ? "" : parsed.errors().front().message;
       }));
  mqtt("qos_detection", &MqttSettings::qos_detection, integer(0, 2));
  mqtt("qos_heartbeat", &MqttSettings::qos_heartbeat, integer(0, 2));
  mqtt("username", &MqttSettings::username, text(any_text));
  mqtt("password_file", &MqttSettings::password_file, text(any_text));
  mqtt("ca_file", &MqttSettings::ca_file, text(any_text));
  mqtt("cert_file", &MqttSettings::cert_file, text(any_text));
  mqtt("key_file", &MqttSettings::key_file, text(any_text));
  mqtt("keepalive_s", &MqttSettings::keepalive_s, integer(5, 3600));
  mqtt("queue_messages", &MqttSettings::queue_messages, integer(1, 100000));
  mqtt("reconnect_backoff_min_ms", &MqttSettings::reconnect_backoff_min_ms, integer(10, 600000));
  mqtt("reconnect_backoff_max_ms", &MqttSettings::reconnect_backoff_max_ms, integer(10, 600000));
  // [view]: the debug stream is an output socket of its own; a change reopens it.
  const auto view = [&s](std::string_view name, auto member, auto codec) {
    s.push_back(make("view", name, R::output, &Config::view, member, std::move(codec)));
  };
  view("stream", &ViewSettings::stream, text([](const std::string& value) -> std::string {
         if (value.empty()) return "";
         auto parsed = parse_udp_destination(value);
         if (!parsed) return parsed.errors().front().message;
         if (!is_loopback(parsed.value().endpoint))
           return "\"" + value + "\": the debug stream has no authentication and goes to the loopback only " +
                  "(127.0.0.0/8 or [::1], e.g. \"127.0.0.1:5610\"); reach it from elsewhere through an SSH "
                  "tunnel";
         return "";
       }));
  view("image_hz", &ViewSettings::image_hz, number(closed(0.0, 30.0)));
  view("image_width", &ViewSettings::image_width, integer(64, 1920));
  // [pipeline]: queues and threads are sized once.
  const auto pipeline = [&s](std::string_view name, auto member, auto codec) {
    s.push_back(make("pipeline", name, R::process, &Config::pipeline, member, std::move(codec)));
  };
  pipeline("workers", &PipelineSettings::workers, integer(1, 64));
  pipeline("scan_queue", &PipelineSettings::scan_queue, integer(2, 65536));
  pipeline("frame_queue", &PipelineSettings::frame_queue, integer(2, 1024));
  pipeline("sync_tolerance_ms", &PipelineSettings::sync_tolerance_ms, optional_number(above(0.0, 1000.0)));
  s.back().effective = [](const Config& config) { return toml_float(sync_tolerance_ms(config)); };
  pipeline("max_frame_wait_ms", &PipelineSettings::max_frame_wait_ms, integer(0, 1000));
  pipeline("shed_policy", &PipelineSettings::shed_policy, choice<ShedPolicy>());
  // [record]
  s.push_back(
      make("record", "directory", R::recorder, &Config::record, &RecordSettings::directory, text(any_text)));
  s.push_back(make("record", "fsync_interval_ms", R::recorder, &Config::record,
                   &RecordSettings::fsync_interval_ms, integer(1, 600000)));
  // [replay]
  s.push_back(
      make("replay", "directory", R::process, &Config::replay, &ReplaySettings::directory, text(any_text)));
  s.push_back(make("replay", "speed", R::process, &Config::replay, &ReplaySettings::speed,
                   number(closed(0.0, 1000.0))));
  return s;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above_cell = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above_cell;
    }
  }
  return row[b.size()];
}

}  // namespace

std::vector<Setting> settings() {
  return build_settings();
}

std::span<const std::string_view> sections() {
  static constexpr std::array<std::string_view, 15> names{
      "node",     "laser", "camera", "calibration", "segmentation", "laser_model", "vision", "fusion",
      "tracking", "alarm", "mqtt",   "view",        "pipeline",     "record",      "replay"};
  return names;
}

std::string_view closest_name(std::string_view name, std::span<const std::string_view> known) {
  std::string_view best;
  std::size_t best_distance = 3;  // more than two edits away is not a typo
  for (const auto candidate : known) {
    const auto distance = edit_distance(name, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

std::string unknown_key_message(std::string_view name, std::span<const std::string_view> known,
                                std::string_view prefix) {
  const auto best = closest_name(name, known);
  std::string message = "unknown key";
  if (!best.empty()) message += "; did you mean " + std::string(prefix) + std::string(best) + "?";
  return message;
}

}  // namespace ugvwatch::config::detail
