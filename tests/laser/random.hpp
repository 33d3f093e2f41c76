// Reproducible random numbers for tests: mt19937_64's output is fixed by the standard, and the
// conversions here are ours, so a seed gives the same data with every standard library.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace ugvwatch::laser::testing {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  bool bernoulli(double p) { return uniform() < p; }
  double normal() {  // Box-Muller
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.141592653589793 * u2);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace ugvwatch::laser::testing
