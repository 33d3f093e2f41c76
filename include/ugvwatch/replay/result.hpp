// Outcome of an operation that can fail for reasons outside the program (disk full, bad file):
// the replay code reports these as values, never by throwing, so a recorder keeps running.
#pragma once

#include <string>

#include "ugvwatch/common/result.hpp"

namespace ugvwatch::replay {

struct Error {
  std::string message;   // names the file, the offset or record, and what is wrong
  int system_errno = 0;  // errno of the failed system call; 0 when the data itself is at fault
};

using Status = ugvwatch::Result<void, Error>;

template <typename T>
using Result = ugvwatch::Result<T, Error>;

}  // namespace ugvwatch::replay
