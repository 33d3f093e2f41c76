// Numbers as text that reads back to the same value: model and calibration files must round-trip.
#pragma once

#include <string>

namespace ugvwatch {

// The shortest decimal text that std::from_chars reads back to exactly `value` ("0.1", "1e-05").
std::string shortest_text(double value);
std::string shortest_text(float value);

}  // namespace ugvwatch
