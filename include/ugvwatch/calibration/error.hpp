// Calibration fails on its input (an unreadable image, too few boards, a degenerate set of views):
// the message names the file or view and what is wrong with it, so that the user knows what to
// capture again.
#pragma once

#include <stdexcept>

namespace ugvwatch::calibration {

class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ugvwatch::calibration
