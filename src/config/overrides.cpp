#include "ugvwatch/config/overrides.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include "errors.hpp"
#include "toml_text.hpp"

namespace ugvwatch::config {
namespace {

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

// TOML bare keys joined by dots; at least "section.key".
std::vector<std::string_view> split_key(std::string_view key) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  const bool bare = std::all_of(parts.begin(), parts.end(), [](std::string_view part) {
    return !part.empty() && std::all_of(part.begin(), part.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
    });
  });
  if (!bare || parts.size() < 2) return {};
  return parts;
}

// Unquoted words are the usual mistake: `--set camera.backend=none` instead of `="none"`.
bool looks_like_bare_word(std::string_view value) {
  if (value == "true" || value == "false" || value == "inf" || value == "nan") return false;
  const char first = value.front();
  return std::isalpha(static_cast<unsigned char>(first)) != 0 || first == '/' || first == '.';
}

std::vector<Error> apply_checked(toml::table& table, std::string_view assignment) {
  const auto fail = [](std::string_view key, std::string message) {
    return std::vector{Error{std::string(detail::override_source), std::string(key), std::move(message)}};
  };
  const auto equals = assignment.find('=');
  if (equals == std::string_view::npos)
    return fail(trim(assignment), "expected section.key=value, e.g. --set 'fusion.rule=\"max\"'");
  const auto key = trim(assignment.substr(0, equals));
  const auto value = trim(assignment.substr(equals + 1));
  const auto parts = split_key(key);
  if (parts.empty())
    return fail(key.empty() ? assignment : key,
                "expected section.key=value with a dotted key such as fusion.rule");
  if (value.empty()) return fail(key, "no value after '='");
  if (value.find_first_of("\r\n") != std::string_view::npos)
    return fail(key, "the value must be on one line");

  toml::table snippet;
  try {
    snippet = toml::parse(std::string(key) + " = " + std::string(value), detail::override_source);
  } catch (const toml::parse_error& error) {
    std::string message =
        std::string(value) + " is not a TOML value (" + std::string(error.description()) + ")";
    if (looks_like_bare_word(value))
      message +=
          "; a string needs quotes: --set '" + std::string(key) + "=" + detail::toml_string(value) + "'";
    return fail(key, std::move(message));
  }

  // Walk both tables down the dotted key. Nodes are moved, never copied: a copy loses its source
  // region, and with it the "--set" that later errors are attributed to.
  toml::table* destination = &table;
  toml::table* source = &snippet;
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked += (i == 0 ? "" : ".") + std::string(parts[i]);
    toml::node* source_child = source->get(parts[i]);
    toml::node* destination_child = destination->get(parts[i]);
    if (destination_child == nullptr) {
      destination->insert(parts[i], std::move(*source_child));
      return {};
    }
    if (!destination_child->is_table())
      return fail(key, walked + " is " + detail::describe(*destination_child) + ", not a table");
    destination = destination_child->as_table();
    source = source_child->as_table();
  }
  destination->insert_or_assign(parts.back(), std::move(*source->get(parts.back())));
  return {};
}

}  // namespace

std::vector<Error> apply_override(toml::table& table, std::string_view assignment) {
  try {
    return apply_checked(table, assignment);
  } catch (const std::exception& error) {  // e.g. std::bad_alloc: the API promises no exceptions
    return {Error{std::string(detail::override_source), std::string(assignment), error.what()}};
  }
}

}  // namespace ugvwatch::config
