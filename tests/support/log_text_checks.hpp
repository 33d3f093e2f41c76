// What a log line may hold (docs/reliability.md, "Logs"): no control byte other than newline and
// tab, and nothing that is not well-formed UTF-8. Used on escaped text and on the whole stderr of
// the processes under test.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

namespace ugvwatch::testing {

// The offset of the first byte that breaks the rule, or nullopt if `text` keeps it. The UTF-8
// check is written independently of the escaping code it tests (RFC 3629's grammar, byte ranges).
inline std::optional<std::size_t> first_unfit_byte(std::string_view text) {
  std::size_t i = 0;
  const auto at = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  while (i < text.size()) {
    const unsigned char b = at(i);
    if (b < 0x80) {
      if ((b < 0x20 && b != '\n' && b != '\t') || b == 0x7f) return i;
      ++i;
      continue;
    }
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xbf;
    if (b >= 0xc2 && b <= 0xdf) n = 1;
    else if (b == 0xe0) { n = 2; lo = 0xa0; }
    else if (b >= 0xe1 && b <= 0xec) n = 2;
    else if (b == 0xed) { n = 2; hi = 0x9f; }
    else if (b >= 0xee && b <= 0xef) n = 2;
    else if (b == 0xf0) { n = 3; lo = 0x90; }
    else if (b >= 0xf1 && b <= 0xf3) n = 3;
    else if (b == 0xf4) { n = 3; hi = 0x8f; }
    else return i;
    if (i + n >= text.size()) return i;  // cut short
    for (std::size_t k = 1; k <= n; ++k) {
      const unsigned char c = at(i + k);
      if (c < (k == 1 ? lo : 0x80) || c > (k == 1 ? hi : 0xbf)) return i;
    }
    // C1 controls (U+0080-U+009F) are controls too, only encoded in two bytes.
    if (b == 0xc2 && at(i + 1) <= 0x9f) return i;
    i += n + 1;
  }
  return std::nullopt;
}

}  // namespace ugvwatch::testing
