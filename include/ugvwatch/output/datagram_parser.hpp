// For clients: one received datagram checked against the schema of docs/alarms.md and turned into a
// typed message. Unknown fields are ignored (a newer sender may add some), `v` must be 1, and any
// other departure from the schema is an error that names the field, e.g. "humans[2].p: not a
// number". Arbitrary bytes are safe to pass: nothing here crashes or throws.
#pragma once

#include <string>
#include <string_view>

#include "ugvwatch/output/alarm_types.hpp"
#include "ugvwatch/output/result.hpp"

namespace ugvwatch::output {

struct ParseError {
  std::string field;    // "humans[2].p", "seq", or "datagram" when the whole text is at fault
  std::string problem;  // "not a number", "missing", ...

  [[nodiscard]] std::string to_string() const { return field + ": " + problem; }
};

[[nodiscard]] Result<AlarmMessage, ParseError> parse_datagram(std::string_view datagram);

}  // namespace ugvwatch::output
