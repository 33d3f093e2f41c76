#include "ugvwatch/config/load.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "consistency.hpp"
#include "errors.hpp"
#include "schema.hpp"
#include "toml_text.hpp"
#include "ugvwatch/config/overrides.hpp"

namespace ugvwatch::config {
namespace {

using detail::ErrorList;
using detail::Reporter;

std::string section_list() {
  std::string list;
  for (const auto section : detail::sections())
    list += (list.empty() ? "[" : ", [") + std::string(section) + "]";
  return list;
}

Config read_root(const toml::table& root, ErrorList& errors) {
  const auto all = detail::settings();
  std::map<std::string_view, std::vector<const detail::Setting*>> by_section;
  for (const auto& setting : all) by_section[setting.section].push_back(&setting);

  Config config;
  detail::KeyLocations located;
  for (const auto& [section_key, section_node] : root) {
    const auto section = section_key.str();
    const auto found_section = by_section.find(section);
    if (found_section == by_section.end()) {
      if (!section_node.is_table()) {
        errors.add(section_node.source(), std::string(section),
                   "a setting outside any section; settings belong in " + section_list());
        continue;
      }
      std::string message = "unknown section [" + std::string(section) + "]";
      if (const auto best = detail::closest_name(section, detail::sections()); !best.empty())
        message += "; did you mean [" + std::string(best) + "]?";
      errors.add(section_node.source(), std::string(section), std::move(message));
      continue;
    }
    const auto* table = section_node.as_table();
    if (table == nullptr) {
      errors.add(section_node.source(), std::string(section),
                 "expected a table [" + std::string(section) + "], got " + detail::describe(section_node));
      continue;
    }
    std::vector<std::string_view> names;
    for (const auto* setting : found_section->second) names.push_back(setting->name);
    for (const auto& [name_key, node] : *table) {
      const auto name = name_key.str();
      const auto key = std::string(section) + "." + std::string(name);
      const detail::Setting* setting = nullptr;
      for (const auto* candidate : found_section->second)
        if (candidate->name == name) setting = candidate;
      if (setting == nullptr) {
        errors.add(node.source(), key, detail::unknown_key_message(name, names, std::string(section) + "."));
        continue;
      }
      located.emplace(key, node.source());
      setting->read(node, config, Reporter(errors, key));
    }
  }
  detail::check_consistency(config, located, errors);
  return config;
}

Result<Config> parse_checked(std::string_view text, std::string_view source_name,
                             std::span<const std::string> overrides) {
  ErrorList errors{std::string(source_name)};
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& error) {
    // Nothing after a syntax error can be trusted to mean what was intended.
    errors.add(error.source(), "", "TOML syntax error: " + std::string(error.description()));
    return errors.take();
  }
  for (const auto& assignment : overrides)
    for (auto& error : apply_override(root, assignment)) errors.add_placed(std::move(error));
  auto config = read_root(root, errors);
  if (!errors.empty()) return errors.take();
  return config;
}

}  // namespace

Result<Config> parse_config(std::string_view toml_text, std::string_view source_name,
                            std::span<const std::string> overrides) {
  try {
    return parse_checked(toml_text, source_name, overrides);
  } catch (const std::exception& error) {  // e.g. std::bad_alloc: the API promises no exceptions
    return std::vector{Error{std::string(source_name), "", std::string("cannot load: ") + error.what()}};
  }
}

Result<Config> load_config(const std::filesystem::path& path, std::span<const std::string> overrides) {
  const auto name = path.string();
  std::error_code status_error;
  if (std::filesystem::is_directory(path, status_error))
    return std::vector{Error{name, "", "cannot read: is a directory"}};
  std::ifstream file(path, std::ios::binary);
  if (!file) return std::vector{Error{name, "", std::string("cannot read: ") + std::strerror(errno)}};
  std::ostringstream content;
  content << file.rdbuf();
  if (file.bad()) return std::vector{Error{name, "", std::string("cannot read: ") + std::strerror(errno)}};
  return parse_config(content.str(), name, overrides);
}

Result<Config> config_from_overrides(std::span<const std::string> overrides) {
  return parse_config("", "built-in defaults", overrides);
}

}  // namespace ugvwatch::config
