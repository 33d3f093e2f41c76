// The SCIP reply layer on its own: ScipStreamParser, then each reply through the decoders a reply
// can meet (decode_scan with the request its echo names and with a fixed one, parse_parameters).
//
// Input: the bytes from the sensor. They are parsed twice, in one piece and one byte at a time,
// which must give the same replies: the parser may not depend on how TCP cut the stream.
#include <cmath>
#include <optional>
#include <vector>

#include "fuzz_targets.hpp"
#include "ugvwatch/hokuyo/scan_decoder.hpp"
#include "ugvwatch/hokuyo/scip_stream_parser.hpp"
#include "ugvwatch/hokuyo/sensor_info.hpp"

namespace ugvwatch::fuzz {

namespace {

using hokuyo::ScipResponse;

struct Parsed {
  std::vector<ScipResponse> replies;
  std::size_t errors = 0;
  hokuyo::ParserCounters counters;
};

Parsed parse(std::span<const char> bytes, std::size_t fragment) {
  Parsed out;
  hokuyo::ScipStreamParser parser([&](const ScipResponse& reply) { out.replies.push_back(reply); },
                                  [&](std::string_view reason) {
                                    require(!reason.empty(), "a dropped reply comes with a reason");
                                    ++out.errors;
                                  });
  for (std::size_t offset = 0; offset < bytes.size(); offset += fragment)
    parser.feed(bytes.subspan(offset, std::min(fragment, bytes.size() - offset)), 0);
  out.counters = parser.counters();
  return out;
}

bool same(const ScipResponse& a, const ScipResponse& b) {
  return a.echo == b.echo && a.status == b.status && a.lines == b.lines;
}

void check_reply_shape(const ScipResponse& reply) {
  require(reply.echo.size() >= 2, "a delivered reply's echo names a command");
  require(reply.status.size() <= 2, "a status has at most two characters");
  const auto well_formed_line = [](const std::string& line) {
    return !line.empty() && line.size() <= hokuyo::ScipStreamParser::kMaxLineLength &&
           line.find('\n') == std::string::npos;
  };
  require(well_formed_line(reply.echo), "the echo is one non-empty line of legal length");
  for (const auto& line : reply.lines)
    require(well_formed_line(line), "every data line is non-empty and short");
}

void check_decoded(const hokuyo::ScanRequest& request, const hokuyo::DecodedScan& scan) {
  const auto values = static_cast<std::size_t>((request.end_step - request.start_step) / request.cluster + 1);
  require(scan.ranges_mm.size() == values, "a decoded scan has one value per requested step");
  require(scan.intensities.size() == (request.with_intensity() ? values : 0), "intensities only with ME/GE");
  const std::uint32_t limit = 1u << (6 * request.encoding_width());
  for (const auto range : scan.ranges_mm) require(range < limit, "a range fits its encoding width");
  require(scan.timestamp_ms < (1u << 24), "the timestamp is 24 bits");
}

void decode_every_way(const ScipResponse& reply) {
  const auto request = hokuyo::parse_scan_echo(reply.echo_body());
  hokuyo::DecodedScan scan;
  if (request) {
    require(request->start_step >= 0 && request->start_step <= request->end_step,
            "a parsed echo has start <= end");
    require(request->cluster >= 1, "a parsed echo has a cluster of at least 1");
    if (hokuyo::decode_scan(reply, *request, scan).ok()) check_decoded(*request, scan);
  }
  // Whatever the echo says: data lines also reach the decoder under the default full-scan request.
  for (const char* command : {"MD", "ME", "GS"}) {
    hokuyo::ScanRequest fixed;
    fixed.command = command;
    fixed.start_step = 0;
    fixed.end_step = 1080;
    if (hokuyo::decode_scan(reply, fixed, scan).ok()) check_decoded(fixed, scan);
  }
  const auto parameters = hokuyo::parse_parameters(reply);
  require(parameters.ok() != !parameters.error_text().empty(),
          "parameters parse to a value or to an error that says something, never neither");
  if (parameters) {
    const auto& p = parameters.value();
    require(p.angular_resolution > 0 && p.rpm > 0 && p.first_step <= p.last_step &&
                p.min_range_mm < p.max_range_mm,
            "accepted parameters are consistent");
    const auto geometry = p.geometry(p.first_step);
    require(std::isfinite(geometry.angle_of_step0_rad) && geometry.scan_period_ns > 0,
            "the geometry of accepted parameters is finite");
  }
}

}  // namespace

void fuzz_scip_replies(Input input) {
  const std::span<const char> bytes(reinterpret_cast<const char*>(input.data()), input.size());
  const Parsed whole = parse(bytes, std::max<std::size_t>(bytes.size(), 1));
  const Parsed bytewise = parse(bytes, 1);
  require(whole.replies.size() == bytewise.replies.size() && whole.errors == bytewise.errors,
          "fragmentation changes neither the replies nor the errors");
  for (std::size_t i = 0; i < whole.replies.size(); ++i)
    require(same(whole.replies[i], bytewise.replies[i]), "fragmentation does not change a reply");
  require(whole.counters.replies == whole.replies.size() && whole.counters.malformed_replies == whole.errors,
          "the counters count the replies delivered and dropped");
  for (const auto& reply : whole.replies) {
    check_reply_shape(reply);
    decode_every_way(reply);
  }
}

}  // namespace ugvwatch::fuzz
