// Outcome of an operation that can fail for reasons outside the program (a bad configuration, a
// camera that is not there, a full disk): a value, or every problem found. Failures travel as
// values, never as exceptions, so the daemon's threads keep running. C++20 has no std::expected;
// this one keeps a list of errors because a configuration wants all of its problems at once.
#pragma once

#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace ugvwatch {

// One problem, printed as "<where>: <key>: <message>", e.g.
// `ugvwatch.toml:14: fusion.rule: "maxx" is not one of "max", "mean", "bayes"`, or for a
// command-line override `--set fusion.rule: "maxx" is not one of ...`. With where and key empty
// it prints as the bare message.
struct Error {
  std::string where;    // "file:line", "file" (no position known) or "--set" (a command-line override)
  std::string key;      // dotted key, e.g. "fusion.rule"; empty for syntax errors and I/O errors
  std::string message;  // what is wrong with it

  [[nodiscard]] std::string to_string() const;

  friend bool operator==(const Error&, const Error&) = default;
};

// All errors, one per line (no trailing newline).
[[nodiscard]] std::string to_string(const std::vector<Error>& errors);

// A problem that is only a message, for the many callers that have no file or key to name.
[[nodiscard]] inline Error error_message(std::string message) {
  return Error{"", "", std::move(message)};
}

template <class T, class E = Error>
class [[nodiscard]] Result {
 public:
  Result(T value) : content_(std::move(value)) {}  // NOLINT(google-explicit-constructor): reads as return
  Result(E error) : content_(std::vector<E>{std::move(error)}) {}  // NOLINT(google-explicit-constructor)
  Result(std::vector<E> errors) : content_(std::move(errors)) {}   // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const { return content_.index() == 0; }
  [[nodiscard]] bool has_value() const { return ok(); }
  explicit operator bool() const { return ok(); }

  // Only when ok().
  [[nodiscard]] const T& value() const& { return std::get<0>(content_); }
  [[nodiscard]] T& value() & { return std::get<0>(content_); }
  [[nodiscard]] T&& value() && { return std::get<0>(std::move(content_)); }

  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  // The first error; only when !ok().
  [[nodiscard]] const E& error() const { return std::get<1>(content_).front(); }

  // Empty when ok().
  [[nodiscard]] const std::vector<E>& errors() const {
    static const std::vector<E> none;
    const auto* list = std::get_if<1>(&content_);
    return list != nullptr ? *list : none;
  }

  [[nodiscard]] std::string error_text() const { return to_string(errors()); }

 private:
  std::variant<T, std::vector<E>> content_;
};

// For operations that produce nothing but can fail: `return {};` on success.
template <class E>
class [[nodiscard]] Result<void, E> {
 public:
  Result() = default;
  Result(E error) : errors_{std::move(error)} {}                 // NOLINT(google-explicit-constructor)
  Result(std::vector<E> errors) : errors_(std::move(errors)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const { return errors_.empty(); }
  [[nodiscard]] bool has_value() const { return ok(); }
  explicit operator bool() const { return ok(); }

  // The first error; only when !ok().
  [[nodiscard]] const E& error() const { return errors_.front(); }
  // Empty when ok().
  [[nodiscard]] const std::vector<E>& errors() const { return errors_; }
  [[nodiscard]] std::string error_text() const { return to_string(errors()); }

 private:
  std::vector<E> errors_;
};

using Status = Result<void>;

}  // namespace ugvwatch
