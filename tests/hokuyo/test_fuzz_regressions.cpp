// Inputs found by fuzzing (fuzz/, docs/fuzzing.md) that once made the SCIP decoding misbehave; each
// is also in the fuzz corpus. Replies are built here from the SCIP 2.0 specification alone.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "ugvwatch/hokuyo/scan_decoder.hpp"
#include "ugvwatch/hokuyo/scan_stream.hpp"

namespace {

using ugvwatch::hokuyo::ScipResponse;

// SCIP line checksum: the low 6 bits of the byte sum, plus 0x30.
std::string checked(const std::string& body) {
  unsigned sum = 0;
  for (const char c : body) sum += static_cast<unsigned char>(c);
  return body + static_cast<char>((sum & 0x3Fu) + 0x30u);
}

// '~' (0x7E) lies outside the 64-character alphabet 0x30..0x6F; the checksum still matches.
const std::string kStampOutsideAlphabet = checked("0~00");

}  // namespace

TEST_CASE("fuzz regression: a scan timestamp with a character outside the SCIP alphabet is refused") {
  // Used to dereference the empty decode result: undefined behaviour, a garbage timestamp.
  ScipResponse reply;
  reply.echo = "GD0000000001";
  reply.status = "00";
  reply.lines = {kStampOutsideAlphabet, checked("1Dh")};  // one range (5432 mm), valid on its own
  ugvwatch::hokuyo::ScanRequest request;
  request.command = "GD";
  ugvwatch::hokuyo::DecodedScan scan;
  const auto decoded = ugvwatch::hokuyo::decode_scan(reply, request, scan);
  CHECK(decoded.error_text() == "bad timestamp line '" + kStampOutsideAlphabet + "'");

  reply.lines[0] = checked("0000");  // the same reply with a valid stamp decodes
  CHECK(ugvwatch::hokuyo::decode_scan(reply, request, scan).ok());
  CHECK(scan.ranges_mm == std::vector<std::uint32_t>{(0x01u << 12) | (0x14u << 6) | 0x38u});
}

TEST_CASE("fuzz regression: a TM1 time with a character outside the SCIP alphabet is no sync sample") {
  // Used to add a sample with an undefined device time, which then anchored the device clock.
  std::vector<std::string> problems;
  ugvwatch::hokuyo::ScanStream stream([](const ugvwatch::Scan&) {},
                                      [&](std::string_view message) { problems.emplace_back(message); });
  const auto feed = [&](const std::string& text) { stream.on_received(2'000, {text.data(), text.size()}); };
  const std::string sent = "TM0;t\nTM1;t\nTM2;t\n";
  stream.on_connected(0, "tcp://127.0.0.1:10940");
  stream.on_sent(1'000, {sent.data(), sent.size()});
  const std::string ok_status = checked("00");
  feed("TM0;t\n" + ok_status + "\n\n");
  feed("TM1;t\n" + ok_status + "\n" + kStampOutsideAlphabet + "\n\n");
  feed("TM2;t\n" + ok_status + "\n\n");
  REQUIRE(problems.size() == 1);
  CHECK(problems[0] == "TM1 reply has a bad time line '" + kStampOutsideAlphabet + "'");
  CHECK_FALSE(stream.clock().synchronised());
  CHECK(stream.parser_counters().replies == 3);
}
