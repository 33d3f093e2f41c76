// Serves scans held in memory (real scans read from a JSON-lines file, say) to the simulated
// sensor or the recording synthesizer, in order, optionally again from the start.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "ugvwatch/scan.hpp"
#include "ugvwatch/sim/simulated_sensor.hpp"

namespace ugvwatch::sim {

// Copies `scan`'s values into a full scan buffer (index = step) from index `first`; the steps it
// does not cover read SCIP error code 1 ("no echo"), as a sensor reports a beam that saw nothing.
void place_scan(const Scan& scan, std::size_t first, std::span<std::uint32_t> ranges_mm,
                std::span<std::uint32_t> intensities);

class ScanListSource final : public ScanSource {
 public:
  // Value i of every scan goes to step first_step + i.
  ScanListSource(std::vector<Scan> scans, int first_step, bool loop);

  bool fill(std::uint64_t scan_index, std::span<std::uint32_t> ranges_mm,
            std::span<std::uint32_t> intensities) override;

  [[nodiscard]] std::size_t served() const { return served_; }

 private:
  std::vector<Scan> scans_;
  std::size_t first_;
  bool loop_;
  std::size_t served_ = 0;
};

}  // namespace ugvwatch::sim
