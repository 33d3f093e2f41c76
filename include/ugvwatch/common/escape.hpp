// Untrusted bytes made fit for a log line. What a sensor, a datagram, a file or a camera driver
// hands us may hold control characters (a terminal obeys them, a log line breaks at them) and
// invalid UTF-8 (journald then stores the whole line as a blob); quoted into a message as they
// are, they reach stderr raw. Every message that quotes such bytes passes them through here
// first (docs/reliability.md, "Logs").
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace ugvwatch {

// How many bytes of untrusted input a message quotes: enough to recognise a SCIP echo or a
// datagram's field, short enough that garbage cannot flood the log.
inline constexpr std::size_t kQuotedBytesLimit = 64;

// Appends `bytes` to `out` as printable text:
//   - printable ASCII is kept, except '\' which becomes "\\";
//   - '\n', '\r', '\t' become "\n", "\r", "\t"; every other control byte (0x00-0x1f, 0x7f) "\xNN";
//   - well-formed UTF-8 is kept, except the characters that control a terminal or the direction
//     of text (C1 controls U+0080-U+009F, U+200E/F, U+2028/9, U+202A-E, U+2066-9), whose bytes
//     become "\xNN" each, as does every byte that is not part of well-formed UTF-8 (overlong
//     forms, surrogates, beyond U+10FFFF, truncated sequences).
// At most `limit` input bytes are shown (a character is never cut in two); the rest is summed up
// as "…(N more)". The result never holds a control byte or invalid UTF-8.
void append_escaped(std::string& out, std::string_view bytes, std::size_t limit = kQuotedBytesLimit);

std::string escape_bytes(std::string_view bytes, std::size_t limit = kQuotedBytesLimit);

// escape_bytes() between single quotes, the way messages quote what they were given.
std::string quote_bytes(std::string_view bytes, std::size_t limit = kQuotedBytesLimit);

}  // namespace ugvwatch
