// Hysteresis over scans for the laser's decision (docs/laser.md, "Keeping a person"): a cluster
// near a human of the last few tenths of a second stays a human down to a lower P_laser. A person's
// leg that turns edge-on or is half hidden for a few scans scores lower than it did; furniture
// that never scored as high is not helped. Measured on held-out real recordings
// (docs/evaluation.md): found legs up at the same false humans per scan.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "ugvwatch/pipeline/seen_human.hpp"

namespace ugvwatch::pipeline {

struct HysteresisOptions {
  double keep_threshold = 1.0;  // P_laser a cluster near a recent human needs; >= threshold: off
  double radius_m = 0.5;        // "near": within this distance of a recent human
  double seconds = 0.5;         // "recent": reported at most this long before the scan
  friend bool operator==(const HysteresisOptions&, const HysteresisOptions&) = default;
};

class HumanHysteresis {
 public:
  // Throws std::invalid_argument unless radius_m > 0 and seconds > 0.
  explicit HumanHysteresis(HysteresisOptions options = {});

  // Starts the scan stamped `stamp_ns`: humans older than `seconds` are forgotten, and all of them
  // when the stamp went back (a replay started over, a clock step).
  void begin_scan(std::int64_t stamp_ns);
  // Whether a human of the recent scans (before this one) lies within radius_m of (x, y).
  [[nodiscard]] bool near_recent(double x, double y) const;
  // Ends the scan begun last with the humans it reported (those kept by this rule included).
  void end_scan(std::span<const SeenHuman> humans);

  // Makes room for scans of up to `humans` humans, so that end_scan() does not allocate for them.
  void reserve(std::size_t humans);

 private:
  struct PastScan {
    std::int64_t stamp_ns = 0;
    std::vector<SeenHuman> humans;
  };
  // 2 s at 40 Hz: with `seconds` above what this holds, the oldest scans go early.
  static constexpr std::size_t kScans = 80;

  HysteresisOptions options_;
  std::vector<PastScan> ring_;
  std::size_t oldest_ = 0;  // index of the oldest scan held
  std::size_t count_ = 0;   // scans held
  std::int64_t stamp_ns_ = 0;
};

}  // namespace ugvwatch::pipeline
