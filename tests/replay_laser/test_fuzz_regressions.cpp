// Inputs found by fuzzing (fuzz/, docs/fuzzing.md) that once made the laser replay misbehave; each
// is also in the fuzz corpus. SCIP replies are built here from the SCIP 2.0 specification alone.
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "support/temp_dir.hpp"
#include "ugvwatch/replay/laser_replay.hpp"
#include "ugvwatch/replay/recording_writer.hpp"

using namespace ugvwatch;
namespace fs = std::filesystem;

namespace {

using ugvwatch::testing::TempDir;

// SCIP line checksum: the low 6 bits of the byte sum, plus 0x30.
std::string checked(const std::string& body) {
  unsigned sum = 0;
  for (const char c : body) sum += static_cast<unsigned char>(c);
  return body + static_cast<char>((sum & 0x3Fu) + 0x30u);
}

// Characters of a value: 6 bits each, most significant first, offset by 0x30.
std::string encoded(std::uint32_t value, int width) {
  std::string out;
  for (int shift = 6 * (width - 1); shift >= 0; shift -= 6)
    out += static_cast<char>(((value >> shift) & 0x3F) + 0x30);
  return out;
}

std::string reply(const std::string& echo, const std::string& status, const std::vector<std::string>& lines) {
  std::string out = echo + "\n" + checked(status) + "\n";
  for (const auto& line : lines) out += line + "\n";
  return out + "\n";
}

std::string info(const std::string& key, const std::string& value) {
  const std::string body = key + ":" + value;
  return body + ";" + checked(body).back();
}

// A data reply to MD0000000201000;t (steps 0..2): stamp, then three 3-character ranges.
std::string scan(std::uint32_t device_ms, std::uint32_t first_range) {
  return reply(
      "MD0000000201000;t", "99",
      {checked(encoded(device_ms, 4)),
       checked(encoded(first_range, 3) + encoded(first_range + 1, 3) + encoded(first_range + 2, 3))});
}

std::span<const std::byte> bytes_of(const std::string& text) {
  return std::as_bytes(std::span(text));
}

std::string parameters_reply() {
  return reply("PP;t", "00",
               {info("MODL", "UTM-30LX-EW"), info("DMIN", "23"), info("DMAX", "60000"), info("ARES", "1440"),
                info("AMIN", "0"), info("AMAX", "1080"), info("AFRT", "540"), info("SCAN", "2400")});
}

constexpr std::int64_t kStartNs = 1'765'700'000'000'000'000;

}  // namespace

TEST_CASE(
    "fuzz regression: every scan of a received record is replayed, also when one record completes several") {
  // A socket read can return several scans at once, and the recorder keeps each read as one record.
  // LaserReplay used to return only the last scan a record completed.
  const TempDir dir;
  replay::Manifest manifest;
  manifest.node = "test";
  {
    auto writer =
        replay::RecordingWriter::create(dir.path(), manifest, replay::RecordingOptions{true, false});
    REQUIRE(writer.ok());
    const std::string sent = "PP;t\nMD0000000201000;t\n";
    const std::string first_read =
        parameters_reply() + reply("MD0000000201000;t", "00", {}) + scan(1000, 500);
    const std::string second_read = scan(1025, 600) + scan(1050, 700);  // two scans in one read
    const std::int64_t t0 = kStartNs;
    REQUIRE(
        writer->append_laser(replay::LaserEventType::connected, t0, bytes_of("tcp://127.0.0.1:10940")).ok());
    REQUIRE(writer->append_laser(replay::LaserEventType::sent, t0 + 1'000, bytes_of(sent)).ok());
    REQUIRE(
        writer->append_laser(replay::LaserEventType::received, t0 + 30'000'000, bytes_of(first_read)).ok());
    REQUIRE(
        writer->append_laser(replay::LaserEventType::received, t0 + 80'000'000, bytes_of(second_read)).ok());
    REQUIRE(writer->close().ok());
  }
  auto replay = replay::LaserReplay::open(dir.path());
  REQUIRE(replay.ok());
  std::vector<std::vector<std::uint32_t>> ranges;
  std::vector<std::uint64_t> seqs;
  while (const Scan* s = replay->next_scan()) {
    ranges.push_back(s->ranges_mm);
    seqs.push_back(s->seq);
  }
  CHECK(ranges == std::vector<std::vector<std::uint32_t>>{{500, 501, 502}, {600, 601, 602}, {700, 701, 702}});
  CHECK(seqs == std::vector<std::uint64_t>{0, 1, 2});
  CHECK(replay->counters().scans == 3);
}

TEST_CASE(
    "fuzz regression: a laser record stamped with no CLOCK_REALTIME time is skipped, not fed to the clock") {
  // A TM1 command recorded as sent at -9.1e18 ns made the sync sample's round trip overflow int64
  // (undefined behaviour), and the garbage sample then anchored the device clock.
  const TempDir dir;
  replay::Manifest manifest;
  manifest.node = "test";
  const std::int64_t t0 = kStartNs;
  {
    auto writer =
        replay::RecordingWriter::create(dir.path(), manifest, replay::RecordingOptions{true, false});
    REQUIRE(writer.ok());
    const std::string received = parameters_reply() + reply("TM0;t", "00", {}) +
                                 reply("TM1;t", "00", {checked(encoded(900, 4))}) +
                                 reply("MD0000000201000;t", "00", {}) + scan(1000, 500);
    REQUIRE(
        writer->append_laser(replay::LaserEventType::connected, t0, bytes_of("tcp://127.0.0.1:10940")).ok());
    REQUIRE(writer->append_laser(replay::LaserEventType::sent, t0 + 1'000, bytes_of("PP;t\nTM0;t\n")).ok());
    REQUIRE(
        writer->append_laser(replay::LaserEventType::sent, -9'144'551'572'281'736'216, bytes_of("TM1;t\n"))
            .ok());
    REQUIRE(
        writer->append_laser(replay::LaserEventType::sent, t0 + 2'000, bytes_of("MD0000000201000;t\n")).ok());
    REQUIRE(writer->append_laser(replay::LaserEventType::received, t0 + 30'000'000, bytes_of(received)).ok());
    REQUIRE(writer->close().ok());
  }
  auto replay = replay::LaserReplay::open(dir.path());
  REQUIRE(replay.ok());
  const Scan* s = replay->next_scan();
  REQUIRE(s != nullptr);
  CHECK(s->ranges_mm == std::vector<std::uint32_t>{500, 501, 502});
  // Without a usable TM1 sample the scan is placed one scan period (25 ms) before it arrived.
  CHECK(s->host_ns == t0 + 30'000'000 - 25'000'000);
  CHECK(replay->counters().unsolicited == 1);  // the TM1 reply: its command was never fed
  CHECK(replay->next_scan() == nullptr);
}
