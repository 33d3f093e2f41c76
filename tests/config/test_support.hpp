// Helpers shared by the configuration tests.
#pragma once

#include <catch2/catch.hpp>
#include <stdexcept>
#include <string>
#include <string_view>

#include "ugvwatch/common/result.hpp"
#include "ugvwatch/config/load.hpp"

namespace ugvwatch::config::testing {

// 1-based number of the first line of `text` that contains `needle`, so that tests state the line
// an error must name by what is on it rather than by counting.
inline int line_of(std::string_view text, std::string_view needle) {
  const auto at = text.find(needle);
  if (at == std::string_view::npos) throw std::invalid_argument("test text lacks " + std::string(needle));
  int line = 1;
  for (std::size_t i = 0; i < at; ++i)
    if (text[i] == '\n') ++line;
  return line;
}

inline std::string where(std::string_view file, int line) {
  return std::string(file) + ":" + std::to_string(line);
}

// The single error of loading `text` as "ugvwatch.toml" (the test fails if there is not exactly one).
inline Error only_error(const std::string& text) {
  const auto result = parse_config(text, "ugvwatch.toml");
  REQUIRE_FALSE(result.ok());
  INFO(result.error_text());
  REQUIRE(result.errors().size() == 1);
  return result.errors()[0];
}

}  // namespace ugvwatch::config::testing
