// Test support: standard base64 (RFC 4648) back to bytes, to read the JPEG of an "image" message.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ugvwatch::testing {

inline std::vector<std::uint8_t> base64_decode(const std::string& text) {
  static const std::string kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> bytes;
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char c : text) {
    if (c == '=') break;
    acc = (acc << 6) | static_cast<std::uint32_t>(kAlphabet.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xFF));
    }
  }
  return bytes;
}

}  // namespace ugvwatch::testing
