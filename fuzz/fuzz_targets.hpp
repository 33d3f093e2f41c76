// The fuzz targets: one entry function per parser of untrusted input. Each takes arbitrary bytes,
// must never crash, and checks invariants of what the parser returns; a broken invariant throws
// InvariantBroken, which libFuzzer reports as a crash and the corpus test as a failure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ugvwatch::fuzz {

using Input = std::span<const std::uint8_t>;

class InvariantBroken : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] void broken(std::string_view what);
inline void require(bool holds, std::string_view what) {
  if (!holds) broken(what);
}

// bytes → hokuyo::ScanStream, as transport events of one connection (see scan_stream_target.cpp).
void fuzz_scan_stream(Input input);
// bytes → ScipStreamParser (fragmentation-independent), then decode_scan and parse_parameters.
void fuzz_scip_replies(Input input);
// bytes → the laser or camera stream file of a recording → RecordingReader, LaserReplay, CameraReplay.
void fuzz_recording(Input input);
// text → config::parse_config; what parses must round-trip through to_toml.
void fuzz_config(Input input);
// bytes → output::parse_datagram; what parses must re-encode and re-parse to the same message.
void fuzz_datagram(Input input);

struct FuzzTarget {
  std::string_view name;  // also the corpus folder (fuzz/corpus/<name>) and executable (fuzz_<name>)
  void (*run)(Input input);
  std::size_t max_len;  // -max_len for libFuzzer: room for a few replies, records or a whole file
};

[[nodiscard]] std::span<const FuzzTarget> fuzz_targets();
[[nodiscard]] const FuzzTarget* find_fuzz_target(std::string_view name);

// Seeds that are built in code rather than kept as files: SCIP replies with their checksums and
// recordings with their CRCs, made with the same encoders the sensor and the recorder use.
struct Seed {
  std::string name;
  std::vector<std::uint8_t> bytes;
};
[[nodiscard]] std::vector<Seed> generated_seeds(std::string_view target);

}  // namespace ugvwatch::fuzz
