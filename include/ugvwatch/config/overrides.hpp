// The `--set section.key=value` step on its own, for callers that hold the parsed TOML table
// (load.hpp's functions call it for you).
#pragma once

#include <toml++/toml.h>

#include <string_view>
#include <vector>

#include "ugvwatch/common/result.hpp"

namespace ugvwatch::config {

// Parses `assignment` as the one-line TOML snippet `key = value` and stores the value into
// `table` at the dotted key, replacing what was there. Only the syntax is checked here (one key,
// a TOML value, no table in the way); whether the key exists and the value fits is decided by the
// validation that follows, whose errors then say `--set <key>`. Returns the errors; empty on success.
[[nodiscard]] std::vector<Error> apply_override(toml::table& table, std::string_view assignment);

}  // namespace ugvwatch::config
