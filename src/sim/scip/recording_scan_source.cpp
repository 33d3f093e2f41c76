#include "ugvwatch/sim/recording_scan_source.hpp"

#include <algorithm>

#include "ugvwatch/sim/scan_list_source.hpp"

namespace ugvwatch::sim {

replay::Result<std::unique_ptr<RecordingScanSource>> RecordingScanSource::open(const std::filesystem::path& dir,
                                                                                bool loop) {
  auto replay = replay::LaserReplay::open(dir);
  if (!replay) return replay.error();
  return std::unique_ptr<RecordingScanSource>(new RecordingScanSource(dir, std::move(replay).value(), loop));
}

RecordingScanSource::RecordingScanSource(std::filesystem::path dir, replay::LaserReplay replay, bool loop)
    : dir_(std::move(dir)), replay_(std::move(replay)), loop_(loop) {}

bool RecordingScanSource::fill(std::uint64_t /*scan_index*/, std::span<std::uint32_t> ranges_mm,
                               std::span<std::uint32_t> intensities) {
  const Scan* scan = replay_.next_scan();
  if (scan == nullptr && loop_ && served_ > 0) {
    auto again = replay::LaserReplay::open(dir_);
    if (!again) return false;
    replay_ = std::move(again).value();
    scan = replay_.next_scan();
  }
  if (scan == nullptr) return false;
  place_scan(*scan, static_cast<std::size_t>(std::max(0, scan->geometry.first_step)), ranges_mm, intensities);
  ++served_;
  return true;
}

}  // namespace ugvwatch::sim
