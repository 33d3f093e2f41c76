#include "errors.hpp"

#include <algorithm>
#include <limits>

namespace ugvwatch::config::detail {

void ErrorList::add(const toml::source_region& region, std::string key, std::string message) {
  const bool from_override = region.path != nullptr && *region.path == override_source;
  if (from_override) {
    entries_.push_back({std::numeric_limits<int>::max(),
                        Error{std::string(override_source), std::move(key), std::move(message)}});
    return;
  }
  if (region.begin.line == 0) {
    add_unlocated(std::move(key), std::move(message));
    return;
  }
  const auto& file = region.path != nullptr ? *region.path : source_name_;
  const auto line = static_cast<int>(region.begin.line);
  entries_.push_back({line, Error{file + ":" + std::to_string(line), std::move(key), std::move(message)}});
}

void ErrorList::add_unlocated(std::string key, std::string message) {
  entries_.push_back(
      {std::numeric_limits<int>::max(), Error{source_name_, std::move(key), std::move(message)}});
}

void ErrorList::add_placed(Error error) {
  entries_.push_back({std::numeric_limits<int>::max(), std::move(error)});
}

std::vector<Error> ErrorList::take() {
  std::stable_sort(entries_.begin(), entries_.end(),
                   [](const Entry& a, const Entry& b) { return a.order < b.order; });
  std::vector<Error> errors;
  errors.reserve(entries_.size());
  for (auto& entry : entries_) errors.push_back(std::move(entry.error));
  entries_.clear();
  return errors;
}

}  // namespace ugvwatch::config::detail
