#include "ugvwatch/sim/scan_list_source.hpp"

#include <algorithm>

namespace ugvwatch::sim {

void place_scan(const Scan& scan, std::size_t first, std::span<std::uint32_t> ranges_mm,
                std::span<std::uint32_t> intensities) {
  std::fill(ranges_mm.begin(), ranges_mm.end(), 1u);
  std::fill(intensities.begin(), intensities.end(), 0u);
  for (std::size_t i = 0; i < scan.ranges_mm.size() && first + i < ranges_mm.size(); ++i) {
    ranges_mm[first + i] = scan.ranges_mm[i];
    if (i < scan.intensities.size() && first + i < intensities.size())
      intensities[first + i] = scan.intensities[i];
  }
}

ScanListSource::ScanListSource(std::vector<Scan> scans, int first_step, bool loop)
    : scans_(std::move(scans)), first_(static_cast<std::size_t>(std::max(0, first_step))), loop_(loop) {}

bool ScanListSource::fill(std::uint64_t /*scan_index*/, std::span<std::uint32_t> ranges_mm,
                          std::span<std::uint32_t> intensities) {
  if (scans_.empty() || (!loop_ && served_ >= scans_.size())) return false;
  place_scan(scans_[served_ % scans_.size()], first_, ranges_mm, intensities);
  ++served_;
  return true;
}

}  // namespace ugvwatch::sim
