// Outcome of an output operation that can fail for reasons outside the program (a socket that
// cannot be opened, a datagram that does not follow the contract): reported as a value, never
// thrown, so the output thread and the listen client keep running.
#pragma once

#include <string>

#include "ugvwatch/common/result.hpp"

namespace ugvwatch::output {

struct Error {
  std::string message;  // names what is wrong (the option, the address, the field)
};

template <typename T, typename E = Error>
using Result = ugvwatch::Result<T, E>;

}  // namespace ugvwatch::output
