#include "toml_text.hpp"

#include <array>
#include <cmath>
#include <cstdio>

#include "ugvwatch/common/number_text.hpp"

namespace ugvwatch::config::detail {

std::string plain_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return shortest_text(value);
}

std::string toml_float(double value) {
  auto text = plain_number(value);
  if (text.find_first_of(".eni") == std::string::npos) text += ".0";  // "e": exponent; "n", "i": nan, inf
  return text;
}

std::string toml_integer(std::int64_t value) {
  return std::to_string(value);
}

std::string toml_bool(bool value) {
  return value ? "true" : "false";
}

std::string toml_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          std::array<char, 8> escaped{};
          std::snprintf(escaped.data(), escaped.size(), "\\u%04x",
                        static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += escaped.data();
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

std::string describe(const toml::node& node) {
  if (const auto* s = node.as_string()) return "a string (" + toml_string(s->get()) + ")";
  if (const auto* i = node.as_integer()) return "an integer (" + toml_integer(i->get()) + ")";
  if (const auto* f = node.as_floating_point())
    return "a floating-point number (" + toml_float(f->get()) + ")";
  if (const auto* b = node.as_boolean()) return "a boolean (" + toml_bool(b->get()) + ")";
  if (node.is_array()) return "an array";
  if (node.is_table()) return "a table";
  if (node.is_date()) return "a date";
  if (node.is_time()) return "a time";
  if (node.is_date_time()) return "a date-time";
  return "an unknown value";
}

}  // namespace ugvwatch::config::detail
