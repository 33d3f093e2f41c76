#include <array>

#include "fuzz_targets.hpp"

namespace ugvwatch::fuzz {

void broken(std::string_view what) {
  throw InvariantBroken("fuzz invariant broken: " + std::string(what));
}

std::span<const FuzzTarget> fuzz_targets() {
  static constexpr std::array targets = {
      FuzzTarget{"scan_stream", fuzz_scan_stream, 16384},
      FuzzTarget{"scip_replies", fuzz_scip_replies, 8192},
      FuzzTarget{"recording", fuzz_recording, 8192},
      FuzzTarget{"config", fuzz_config, 12288},
      // A little over the 1400-byte limit, so that the size check is exercised too.
      FuzzTarget{"datagram", fuzz_datagram, 1600},
  };
  return targets;
}

const FuzzTarget* find_fuzz_target(std::string_view name) {
  for (const auto& target : fuzz_targets())
    if (target.name == name) return &target;
  return nullptr;
}

}  // namespace ugvwatch::fuzz
