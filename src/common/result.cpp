#include "ugvwatch/common/result.hpp"

namespace ugvwatch {

std::string Error::to_string() const {
  std::string text = where;
  // "--set fusion.rule: ..." reads as the command line it names; "file:line: key: ..." as a compiler's.
  const bool override_place = where == "--set";
  if (!key.empty()) text += (text.empty() ? "" : override_place ? " " : ": ") + key;
  if (!message.empty()) text += (text.empty() ? "" : ": ") + message;
  return text;
}

std::string to_string(const std::vector<Error>& errors) {
  std::string text;
  for (const auto& error : errors) {
    if (!text.empty()) text += '\n';
    text += error.to_string();
  }
  return text;
}

}  // namespace ugvwatch
