// Reading a configuration: TOML text (or a file) plus command-line overrides, validated as a
// whole. Nothing throws; every problem comes back as an Error naming the key and the line.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "ugvwatch/common/result.hpp"
#include "ugvwatch/config/config.hpp"

namespace ugvwatch::config {

// `overrides` are "section.key=value" assignments (`--set`), value in TOML syntax. They replace
// the file's values before validation, so a setting is checked the same way wherever it comes
// from. Keys absent from both keep their defaults.
[[nodiscard]] Result<Config> parse_config(std::string_view toml_text, std::string_view source_name,
                                          std::span<const std::string> overrides = {});

// Errors name the file as `path` is written.
[[nodiscard]] Result<Config> load_config(const std::filesystem::path& path,
                                         std::span<const std::string> overrides = {});

// The defaults with only the overrides applied (ugvwatchd started without --config).
[[nodiscard]] Result<Config> config_from_overrides(std::span<const std::string> overrides);

}  // namespace ugvwatch::config
