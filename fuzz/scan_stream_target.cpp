// The live decoding path: transport events of one connection into hokuyo::ScanStream.
//
// Input: byte 0 chooses the scan command that was sent (after a full handshake), byte 1 seeds the
// fragmentation of the rest, which is what the sensor sent back. Fragment sizes and the odd
// reconnection come from that seed rather than from bytes in the stream, so that the stream part of
// a seed is verbatim SCIP that the fuzzer mutates as such.
#include <array>
#include <optional>
#include <string>

#include "fuzz_targets.hpp"
#include "ugvwatch/hokuyo/scan_stream.hpp"

namespace ugvwatch::fuzz {

namespace {

struct SentScan {
  std::string_view command;  // as sent, without the LF
  int start_step;
  int end_step;
  int cluster;  // as sent; 0 means 1 in SCIP
  bool intensities;
  int encoding_width;  // characters per value
};

// Every scan command form: streaming and one-shot, 2- and 3-character encodings, with and without
// intensities, clustered, a single step, and one without a tag.
constexpr std::array<SentScan, 8> kSentScans = {{
    {"MD0000108001000;fz", 0, 1080, 1, false, 3},
    {"ME0500054001000;fz", 500, 540, 1, true, 3},
    {"MD0044072503000;fz", 44, 725, 3, false, 3},
    {"MS0000076802000;fz", 0, 768, 2, false, 2},
    {"GD0000108001;fz", 0, 1080, 1, false, 3},
    {"GE0540055000;fz", 540, 550, 0, true, 3},
    {"GS0100020010;fz", 100, 200, 10, false, 2},
    {"MD0540054000000", 540, 540, 0, false, 3},
}};

// What the driver's handshake sends before the scan command (scip_handshake.cpp).
constexpr std::string_view kHandshake =
    "SCIP2.0\nQT;fz\nVV;fz\nPP;fz\nII;fz\nTM0;fz\nTM1;fz\nTM2;fz\nBM;fz\n";

constexpr std::int64_t kStreamStartNs = 1'765'700'000'000'000'000;
constexpr std::int64_t kNsPerChunk = 1'000'000;

// splitmix64: fragment sizes that are cheap, deterministic and spread over every size class.
class Fragmenter {
 public:
  explicit Fragmenter(std::uint8_t seed) : state_(seed), max_size_(kMaxSizes[seed & 3u]) {}
  std::size_t next_size() { return 1 + static_cast<std::size_t>(next() % max_size_); }
  bool reconnect_now(std::uint8_t seed) { return (seed & 4u) != 0 && next() % 32 == 0; }

 private:
  static constexpr std::array<std::uint64_t, 4> kMaxSizes = {1, 16, 256, 1u << 20};
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
  std::uint64_t max_size_;
};

std::span<const char> as_chars(std::string_view text) {
  return {text.data(), text.size()};
}

}  // namespace

void fuzz_scan_stream(Input input) {
  if (input.size() < 2) return;
  const SentScan& sent = kSentScans[input[0] % kSentScans.size()];
  const std::uint8_t fragment_seed = input[1];
  const auto received = input.subspan(2);

  const int cluster = sent.cluster == 0 ? 1 : sent.cluster;
  const auto expected_values = static_cast<std::size_t>((sent.end_step - sent.start_step) / cluster + 1);
  const std::uint32_t value_limit = 1u << (6 * sent.encoding_width);

  std::int64_t now_ns = kStreamStartNs;
  std::uint64_t delivered = 0;
  std::optional<std::int64_t> last_device_ms;
  hokuyo::ScanStream* stream_ptr = nullptr;
  hokuyo::ScanStream stream([&](const Scan& scan) {
    require(scan.seq == delivered, "scan seq counts the delivered scans from 0 without gaps");
    ++delivered;
    require(scan.received_ns == now_ns, "a scan's received_ns is the time of the bytes that completed it");
    require(!last_device_ms || scan.device_ms >= *last_device_ms,
            "the unwrapped device time never decreases");
    last_device_ms = scan.device_ms;
    require(scan.ranges_mm.size() == expected_values, "a scan has one value per requested (clustered) step");
    require(scan.intensities.size() == (sent.intensities ? expected_values : 0),
            "intensities come with ME/GE, one per range, and only then");
    for (const auto range : scan.ranges_mm) require(range < value_limit, "a range fits its encoding width");
    for (const auto intensity : scan.intensities)
      require(intensity < value_limit, "an intensity fits its width");
    require(scan.geometry.first_step == sent.start_step, "the scan starts at the requested step");
    require(scan.geometry.cluster == cluster, "the scan's cluster is the requested one");
    const int last = scan.geometry.last_step(scan.ranges_mm.size());
    require(last >= sent.end_step && last < sent.end_step + cluster,
            "the scan covers exactly the requested steps");
    const auto& parameters = stream_ptr->parameters();
    require(parameters.has_value(), "no scan is delivered before the sensor parameters");
    require(scan.geometry.min_range_mm == parameters->min_range_mm &&
                scan.geometry.max_range_mm == parameters->max_range_mm,
            "the range limits are the sensor's DMIN/DMAX");
    require(scan.geometry.angle_increment_rad > 0, "the angular increment comes from a positive ARES");
  });
  stream_ptr = &stream;

  const std::string commands = std::string(kHandshake) + std::string(sent.command) + "\n";
  const auto connect = [&] {
    stream.on_connected(now_ns, "tcp://127.0.0.1:10940");
    stream.on_sent(now_ns, as_chars(commands));
  };
  connect();

  Fragmenter fragmenter(fragment_seed);
  std::size_t offset = 0;
  while (offset < received.size()) {
    now_ns += kNsPerChunk;
    if (fragmenter.reconnect_now(fragment_seed)) {
      stream.on_disconnected(now_ns, "fuzz: connection lost");
      connect();
    }
    const auto size = std::min(fragmenter.next_size(), received.size() - offset);
    stream.on_received(now_ns, {reinterpret_cast<const char*>(received.data() + offset), size});
    offset += size;
  }
  stream.on_disconnected(now_ns, "fuzz: end of input");

  const auto& counters = stream.counters();
  require(counters.scans == delivered, "the scan counter counts the scans delivered");
  require(stream.parser_counters().replies >= counters.scans, "every scan came from a well-formed reply");
}

}  // namespace ugvwatch::fuzz
