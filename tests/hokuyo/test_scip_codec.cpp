// Decoding against byte strings written out from the SCIP 2.0 specification's rules by hand,
// not produced by our own encoder.
#include <catch2/catch.hpp>

#include <random>

#include "support/log_text_checks.hpp"
#include "ugvwatch/hokuyo/scan_decoder.hpp"
#include "ugvwatch/hokuyo/scan_stream.hpp"
#include "ugvwatch/hokuyo/scip_codec.hpp"
#include "ugvwatch/hokuyo/scip_stream_parser.hpp"
#include "ugvwatch/hokuyo/sensor_info.hpp"

using namespace ugvwatch::hokuyo;

TEST_CASE("character decoding follows the specification's examples", "[scip][codec]") {
  CHECK(decode_value("CB") == 1234u);      // 2-character encoding
  CHECK(decode_value("1Dh") == 5432u);     // 3-character encoding
  CHECK(decode_value("m2@0") == 16000000u);  // 4-character encoding (timestamps)
  CHECK(decode_value("0") == 0u);
  CHECK(decode_value("o") == 63u);
  CHECK_FALSE(decode_value("/").has_value());  // below '0'
  CHECK_FALSE(decode_value("p").has_value());  // above 'o'
  CHECK_FALSE(decode_value("").has_value());
  CHECK_FALSE(decode_value("00000").has_value());
}

TEST_CASE("encoding matches the specification's examples", "[scip][codec]") {
  std::string out;
  encode_value(1234, 2, out);
  encode_value(5432, 3, out);
  encode_value(16000000, 4, out);
  CHECK(out == "CB1Dhm2@0");
}

TEST_CASE("checksums of known status and parameter lines", "[scip][codec]") {
  CHECK(scip_checksum("00") == 'P');
  CHECK(scip_checksum("99") == 'b');
  CHECK(scip_checksum("02") == 'R');
  CHECK(verify_parameter_line("DMIN:23;7") == std::optional<std::string_view>("DMIN:23"));
  CHECK(verify_parameter_line("DMAX:60000;J").has_value());
  CHECK(verify_parameter_line("ARES:1440;^").has_value());
  CHECK_FALSE(verify_parameter_line("DMIN:23;8").has_value());
  CHECK_FALSE(verify_parameter_line("DMIN:237").has_value());
  CHECK(verify_data_line("m2@0?") == std::optional<std::string_view>("m2@0"));
  CHECK_FALSE(verify_data_line("m2@0@").has_value());
}

namespace {
std::vector<ScipResponse> parse_all(std::string_view bytes, std::vector<std::string>* errors = nullptr) {
  std::vector<ScipResponse> out;
  ScipStreamParser parser([&](const ScipResponse& r) { out.push_back(r); },
                          [&](std::string_view e) {
                            if (errors) errors->emplace_back(e);
                          });
  parser.feed(bytes, 42);
  return out;
}
}  // namespace

TEST_CASE("an MD reply decodes to its ranges, error codes kept", "[scip][codec]") {
  const auto replies = parse_all("MD0000000201000\n99b\nm2@0?\n1Dh0CB00Fh\n\n");
  REQUIRE(replies.size() == 1);
  const auto& r = replies[0];
  CHECK(r.echo == "MD0000000201000");
  CHECK(r.status == "99");
  CHECK(r.received_ns == 42);
  const auto request = parse_scan_echo(r.echo_body());
  REQUIRE(request);
  CHECK(request->start_step == 0);
  CHECK(request->end_step == 2);
  CHECK(request->value_count() == 3);
  DecodedScan scan;
  REQUIRE(decode_scan(r, *request, scan).ok());
  CHECK(scan.timestamp_ms == 16000000u);
  CHECK(scan.ranges_mm == std::vector<std::uint32_t>{5432, 1234, 22});
}

TEST_CASE("data split over 64-character lines is reassembled across the boundary", "[scip][codec]") {
  // 30 steps x 3 characters = 90: one full line of 64 and one of 26; value 22 straddles the break.
  const std::string reply =
      "MD0000002901000\n99b\nm2@0?\n"
      "0?X0?_0?f0?m0@40@;0@B0@I0@P0@W0@^0@e0@l0A30A:0AA0AH0AO0AV0A]0Ad0J\n"
      "Ak0B20B90B@0BG0BN0BU0B\\0Bc@\n\n";
  const auto replies = parse_all(reply);
  REQUIRE(replies.size() == 1);
  const auto request = parse_scan_echo(replies[0].echo_body());
  REQUIRE(request);
  DecodedScan scan;
  REQUIRE(decode_scan(replies[0], *request, scan).ok());
  REQUIRE(scan.ranges_mm.size() == 30);
  for (std::size_t i = 0; i < 30; ++i) CHECK(scan.ranges_mm[i] == 1000 + 7 * i);
}

TEST_CASE("an ME reply interleaves range and intensity", "[scip][codec]") {
  const auto replies = parse_all("ME0100010101000\n99b\nm2@0?\n0^h0GL66X0<Pi\n\n");
  REQUIRE(replies.size() == 1);
  const auto request = parse_scan_echo(replies[0].echo_body());
  REQUIRE(request);
  CHECK(request->with_intensity());
  DecodedScan scan;
  REQUIRE(decode_scan(replies[0], *request, scan).ok());
  CHECK(scan.ranges_mm == std::vector<std::uint32_t>{3000, 25000});
  CHECK(scan.intensities == std::vector<std::uint32_t>{1500, 800});
}

TEST_CASE("a scan with a bad checksum or wrong length is rejected with a reason", "[scip][codec]") {
  DecodedScan scan;
  SECTION("data checksum") {
    const auto replies = parse_all("MD0000000201000\n99b\nm2@0?\n1Dh0CB00Fi\n\n");
    REQUIRE(replies.size() == 1);
    CHECK(decode_scan(replies[0], *parse_scan_echo(replies[0].echo_body()), scan)
              .error_text()
              .find("checksum") != std::string::npos);
  }
  SECTION("timestamp checksum") {
    const auto replies = parse_all("MD0000000201000\n99b\nm2@0@\n1Dh0CB00Fh\n\n");
    CHECK(decode_scan(replies[0], *parse_scan_echo(replies[0].echo_body()), scan)
              .error_text()
              .find("timestamp") != std::string::npos);
  }
  SECTION("one value short") {
    // Steps 0..3 requested, three values sent.
    const auto replies = parse_all("MD0000000301000\n99b\nm2@0?\n1Dh0CB00Fh\n\n");
    CHECK(decode_scan(replies[0], *parse_scan_echo(replies[0].echo_body()), scan)
              .error_text()
              .find("expected 12") != std::string::npos);
  }
}

TEST_CASE("a bad status checksum drops the reply and the next one still parses", "[scip][codec]") {
  std::vector<std::string> errors;
  const auto replies = parse_all("MD0000000201000\n99c\nm2@0?\n1Dh0CB00Fh\n\nBM\n00P\n\n", &errors);
  REQUIRE(replies.size() == 1);
  CHECK(replies[0].echo == "BM");
  REQUIRE(errors.size() == 1);
  CHECK(errors[0].find("status") != std::string::npos);
}

TEST_CASE("fragmented bytes give the same replies as one chunk", "[scip][codec]") {
  const std::string bytes = "VV\n00P\nPROT:SCIP 2.0;N\n\nMD0000000201000\n99b\nm2@0?\n1Dh0CB00Fh\n\n";
  std::vector<ScipResponse> whole = parse_all(bytes);
  for (std::size_t chunk = 1; chunk <= 7; ++chunk) {
    std::vector<ScipResponse> parts;
    ScipStreamParser parser([&](const ScipResponse& r) { parts.push_back(r); }, {});
    for (std::size_t i = 0; i < bytes.size(); i += chunk) {
      const auto n = std::min(chunk, bytes.size() - i);
      parser.feed(std::span<const char>(bytes.data() + i, n), 42);
    }
    REQUIRE(parts.size() == whole.size());
    for (std::size_t k = 0; k < parts.size(); ++k) {
      CHECK(parts[k].echo == whole[k].echo);
      CHECK(parts[k].lines == whole[k].lines);
    }
  }
}

TEST_CASE("an endless line of garbage is bounded and the stream recovers", "[scip][codec]") {
  std::string bytes(10000, 'x');
  bytes += "\n\nBM;a\n00P\n\n";
  std::vector<std::string> errors;
  const auto replies = parse_all(bytes, &errors);
  REQUIRE(replies.size() == 1);
  CHECK(replies[0].echo == "BM;a");
  CHECK(replies[0].tag() == "a");
  CHECK(errors.size() == 1);
}

TEST_CASE("PP reply gives the sensor geometry", "[scip][codec]") {
  const auto replies = parse_all(
      "PP\n00P\nMODL:UTM-30LX-EW;I\nDMIN:23;7\nDMAX:60000;J\nARES:1440;^\nAMIN:0;?\nAMAX:1080;Z\nAFRT:540;0\n"
      "SCAN:2400;U\n\n");
  REQUIRE(replies.size() == 1);
  const auto parsed = parse_parameters(replies[0]);
  REQUIRE(parsed.ok());
  const auto& p = parsed.value();
  CHECK(p.model == "UTM-30LX-EW");
  CHECK(p.min_range_mm == 23);
  CHECK(p.max_range_mm == 60000);
  CHECK(p.angular_resolution == 1440);
  CHECK(p.last_step == 1080);
  CHECK(p.front_step == 540);
  const auto g = p.geometry(0);
  CHECK(g.scan_period_ns == 25'000'000);
  CHECK(g.bearing_rad(540) == Approx(0.0).margin(1e-12));
  CHECK(g.bearing_rad(0) == Approx(-135.0 * M_PI / 180.0));
  CHECK(g.bearing_rad(1080) == Approx(135.0 * M_PI / 180.0));
}

TEST_CASE("PP reply with a corrupt line names it", "[scip][codec]") {
  const auto replies = parse_all("PP\n00P\nDMIN:23;8\n\n");
  REQUIRE(replies.size() == 1);
  const auto parsed = parse_parameters(replies[0]);
  REQUIRE_FALSE(parsed.ok());
  CHECK(parsed.error_text().find("DMIN:23;8") != std::string::npos);
}

TEST_CASE("status meanings are looked up per command", "[scip][codec]") {
  CHECK(status_meaning("BM", "02") == "laser is already on");
  CHECK(status_meaning("MD", "04") == "end step out of range");
  CHECK(status_meaning("MD", "55").find("hardware") != std::string_view::npos);
}

namespace {
// The problems a ScanStream reports for `received`, after `sent` went out on the connection.
std::vector<std::string> problems_of(std::string_view sent, std::string_view received) {
  std::vector<std::string> problems;
  ScanStream stream([](const ugvwatch::Scan&) {}, [&](std::string_view m) { problems.emplace_back(m); });
  stream.on_connected(1, "test");
  stream.on_sent(2, std::span<const char>(sent.data(), sent.size()));
  stream.on_received(3, std::span<const char>(received.data(), received.size()));
  return problems;
}
}  // namespace

TEST_CASE("the sensor's bytes are quoted escaped and bounded in every problem reported",
          "[scip][codec][logs]") {
  // An echo that answers nothing, holding a terminal escape and a byte that is not UTF-8.
  auto problems = problems_of("BM;a\n", "\x1b[2J\x82;a\n00P\n\n");
  REQUIRE(problems.size() == 1);
  CHECK(problems[0] == "reply '\\x1b[2J\\x82;a' answers no command sent on this connection");
  // A status line that is not one.
  problems = problems_of("BM;a\n", "BM;a\n0\x07\x07\x07\n\n");
  REQUIRE(problems.size() == 1);
  CHECK(problems[0] == "status line '0\\x07\\x07\\x07' has 4 characters");
  // A PP reply with a line of garbage: quoted, and no longer than the limit.
  problems = problems_of("PP\n", "PP\n00P\n" + std::string(200, '\xff') + "\n\n");
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].find("\\xff\\xff") != std::string::npos);
  CHECK(problems[0].find("(136 more)") != std::string::npos);
}

TEST_CASE("random garbage in a scan stream gives problem messages fit for a log line", "[scip][codec][logs]") {
  // A streaming request and its replies, with random bytes (0..255, newlines included) spliced
  // in anywhere: in echoes, status lines, data lines and between replies.
  const std::string sent = "PP;t\nMD0000000201000;t\n";
  const std::string pp =
      "PP;t\n00P\nMODL:UTM-30LX-EW;I\nDMIN:23;7\nDMAX:60000;J\nARES:1440;^\nAMIN:0;?\nAMAX:1080;Z\nAFRT:540;0\n"
      "SCAN:2400;U\n\n";
  const std::string scan = "MD0000000201000;t\n99b\nm2@0?\n1Dh0CB00Fh\n\n";
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> length(1, 40);
  std::size_t reported = 0;
  for (int round = 0; round < 300; ++round) {
    std::string received = pp;
    for (int k = 0; k < 20; ++k) {
      std::string reply = scan;
      std::uniform_int_distribution<std::size_t> where(0, reply.size());
      std::string garbage(static_cast<std::size_t>(length(rng)), '\0');
      for (auto& c : garbage) c = static_cast<char>(byte(rng));
      reply.insert(where(rng), garbage);
      received += reply;
    }
    for (const auto& problem : problems_of(sent, received)) {
      ++reported;
      INFO("round " << round);
      REQUIRE_FALSE(ugvwatch::testing::first_unfit_byte(problem).has_value());
      REQUIRE(problem.find('\n') == std::string::npos);  // one problem, one line
      REQUIRE(problem.size() < 400);
    }
  }
  CHECK(reported > 1000);  // the garbage was seen, and reported
}
