#include "ugvwatch/common/escape.hpp"

#include <cstdint>

namespace ugvwatch {

namespace {

// The length of the well-formed UTF-8 sequence at the start of `s` (RFC 3629, table 3-7 of the
// Unicode standard), or 0 if there is none.
std::size_t utf8_sequence(std::string_view s, char32_t& code) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  const unsigned char b0 = byte(0);
  std::size_t length = 0;
  unsigned char low = 0x80;
  unsigned char high = 0xbf;
  if (b0 >= 0xc2 && b0 <= 0xdf) {
    length = 2;
    code = b0 & 0x1fu;
  } else if (b0 >= 0xe0 && b0 <= 0xef) {
    length = 3;
    code = b0 & 0x0fu;
    if (b0 == 0xe0) low = 0xa0;   // overlong
    if (b0 == 0xed) high = 0x9f;  // surrogates
  } else if (b0 >= 0xf0 && b0 <= 0xf4) {
    length = 4;
    code = b0 & 0x07u;
    if (b0 == 0xf0) low = 0x90;   // overlong
    if (b0 == 0xf4) high = 0x8f;  // beyond U+10FFFF
  } else {
    return 0;
  }
  if (s.size() < length) return 0;
  for (std::size_t i = 1; i < length; ++i) {
    const unsigned char b = byte(i);
    const unsigned char lo = i == 1 ? low : 0x80;
    const unsigned char hi = i == 1 ? high : 0xbf;
    if (b < lo || b > hi) return 0;
    code = (code << 6) | (b & 0x3fu);
  }
  return length;
}

// Characters that are well-formed but steer a terminal or the direction of the text around them.
bool is_format_control(char32_t c) {
  return (c >= 0x80 && c <= 0x9f) || c == 0x200e || c == 0x200f || c == 0x2028 || c == 0x2029 ||
         (c >= 0x202a && c <= 0x202e) || (c >= 0x2066 && c <= 0x2069);
}

void append_hex(std::string& out, unsigned char b) {
  constexpr char digits[] = "0123456789abcdef";
  out += "\\x";
  out.push_back(digits[b >> 4]);
  out.push_back(digits[b & 0x0f]);
}

}  // namespace

void append_escaped(std::string& out, std::string_view bytes, std::size_t limit) {
  std::size_t i = 0;
  while (i < bytes.size()) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c < 0x80) {
      if (i + 1 > limit) break;
      switch (c) {
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        default:
          if (c < 0x20 || c == 0x7f)
            append_hex(out, c);
          else
            out.push_back(static_cast<char>(c));
      }
      ++i;
      continue;
    }
    char32_t code = 0;
    const auto length = utf8_sequence(bytes.substr(i), code);
    const auto shown = length == 0 ? 1 : length;
    if (i + shown > limit) break;
    if (length == 0 || is_format_control(code)) {
      for (std::size_t k = 0; k < shown; ++k) append_hex(out, static_cast<unsigned char>(bytes[i + k]));
    } else {
      out.append(bytes.substr(i, length));
    }
    i += shown;
  }
  if (i < bytes.size()) {
    out += "\u2026(";
    out += std::to_string(bytes.size() - i);
    out += " more)";
  }
}

std::string escape_bytes(std::string_view bytes, std::size_t limit) {
  std::string out;
  append_escaped(out, bytes, limit);
  return out;
}

std::string quote_bytes(std::string_view bytes, std::size_t limit) {
  std::string out = "'";
  append_escaped(out, bytes, limit);
  out.push_back('\'');
  return out;
}

}  // namespace ugvwatch
