// Collects the problems of one load, each with the place it comes from, and hands them back in
// the order of the file (command-line overrides last).
#pragma once

#include <toml++/toml.h>

#include <string>
#include <string_view>
#include <vector>

#include "ugvwatch/common/result.hpp"

namespace ugvwatch::config::detail {

// Values parsed from a `--set` carry this as their source path, so that an error names the
// override instead of a file line.
inline constexpr std::string_view override_source = "--set";

class ErrorList {
 public:
  explicit ErrorList(std::string source_name) : source_name_(std::move(source_name)) {}

  void add(const toml::source_region& region, std::string key, std::string message);
  void add_unlocated(std::string key, std::string message);
  // An error that already carries its place (from apply_override); kept after the file's errors.
  void add_placed(Error error);

  [[nodiscard]] bool empty() const { return entries_.empty(); }
  [[nodiscard]] std::vector<Error> take();

 private:
  struct Entry {
    int order;  // line in the file; overrides and unlocated errors after every line
    Error error;
  };
  std::string source_name_;
  std::vector<Entry> entries_;
};

// Reports problems of one key (and, with sub(), of its elements: "alarm.destinations[1]").
class Reporter {
 public:
  Reporter(ErrorList& errors, std::string key) : errors_(&errors), key_(std::move(key)) {}

  void operator()(const toml::node& at, std::string message) const {
    errors_->add(at.source(), key_, std::move(message));
  }
  [[nodiscard]] Reporter sub(std::string_view suffix) const {
    return Reporter(*errors_, key_ + std::string(suffix));
  }
  [[nodiscard]] const std::string& key() const { return key_; }

 private:
  ErrorList* errors_;
  std::string key_;
};

}  // namespace ugvwatch::config::detail
