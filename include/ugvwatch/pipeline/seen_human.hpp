// A human a cycle reported, as the rules over scans remember it (hysteresis, alarm confirmation).
#pragma once

namespace ugvwatch::pipeline {

struct SeenHuman {
  double x = 0;  // m, laser frame
  double y = 0;
  bool in_zone = false;
};

}  // namespace ugvwatch::pipeline
