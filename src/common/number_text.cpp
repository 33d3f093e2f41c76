#include "ugvwatch/common/number_text.hpp"

#include <array>
#include <charconv>

namespace ugvwatch {

namespace {

template <typename T>
std::string shortest(T value) {
  std::array<char, 64> buffer{};  // the longest shortest form of a double is 24 characters
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return {buffer.data(), result.ptr};
}

}  // namespace

std::string shortest_text(double value) {
  return shortest(value);
}
std::string shortest_text(float value) {
  return shortest(value);
}

}  // namespace ugvwatch
