#include "ugvwatch/hokuyo/scan_stream.hpp"

#include <algorithm>
#include <utility>

#include "ugvwatch/hokuyo/scip_codec.hpp"
#include "ugvwatch/common/escape.hpp"

namespace ugvwatch::hokuyo {

namespace {
// Enough for a handshake and a stream; older entries are commands the sensor never answered.
constexpr std::size_t kMaxOutstanding = 32;
// "MD" + start + end + cluster + interval: the part of a streaming echo that does not change
// from scan to scan (the remaining-scan count after it does).
constexpr std::size_t kStreamingEchoStem = 13;

bool is_streaming_scan(std::string_view echo) {
  return echo.size() >= 2 && echo[0] == 'M' && is_scan_command(echo.substr(0, 2));
}

std::string_view body_of(std::string_view echo) { return echo.substr(0, echo.find(';')); }
std::string_view tag_of(std::string_view echo) {
  const auto pos = echo.find(';');
  return pos == std::string_view::npos ? std::string_view() : echo.substr(pos + 1);
}
}  // namespace

ScanStream::ScanStream(ScanHandler on_scan, Reporter on_problem)
    : on_scan_(std::move(on_scan)),
      on_problem_(std::move(on_problem)),
      parser_([this](const ScipResponse& r) { handle_reply(r); },
              [this](std::string_view reason) {
                ++counters_.dropped_replies;
                // While a stream runs, what cannot be parsed is almost always a lost scan.
                if (streaming()) ++counters_.dropped_scans;
                problem(reason);
              }) {}

bool ScanStream::streaming() const {
  return std::any_of(sent_.begin(), sent_.end(), [](const SentCommand& s) { return is_streaming_scan(s.echo); });
}

void ScanStream::problem(std::string_view message) {
  if (on_problem_) on_problem_(message);
}

void ScanStream::on_connected(std::int64_t /*host_ns*/, std::string_view /*address*/) {
  ++counters_.connections;
  parser_.reset();
  sent_.clear();
  partial_command_.clear();
  time_adjust_mode_ = false;
  clock_.begin_session();
}

void ScanStream::on_disconnected(std::int64_t /*host_ns*/, std::string_view /*reason*/) {
  parser_.reset();
  sent_.clear();
  partial_command_.clear();
}

void ScanStream::on_sent(std::int64_t host_ns, std::span<const char> bytes) {
  for (const char c : bytes) {
    if (c != '\n') {
      partial_command_.push_back(c);
      continue;
    }
    if (!partial_command_.empty()) {
      sent_.push_back({partial_command_, host_ns});
      if (sent_.size() > kMaxOutstanding) sent_.pop_front();
    }
    partial_command_.clear();
  }
}

void ScanStream::on_received(std::int64_t host_ns, std::span<const char> bytes) { parser_.feed(bytes, host_ns); }

std::optional<std::int64_t> ScanStream::match_sent(const ScipResponse& reply) {
  const std::string_view echo = reply.echo;
  const bool streaming = is_streaming_scan(echo);
  for (auto it = sent_.begin(); it != sent_.end(); ++it) {
    const std::string_view sent = it->echo;
    if (sent == echo) {
      const auto t = it->sent_ns;
      // A streaming command stays outstanding for its data replies.
      if (!streaming) sent_.erase(it);
      return t;
    }
    if (streaming && is_streaming_scan(sent) && body_of(sent).size() == body_of(echo).size() &&
        body_of(echo).size() >= kStreamingEchoStem &&
        sent.substr(0, kStreamingEchoStem) == echo.substr(0, kStreamingEchoStem) && tag_of(sent) == tag_of(echo)) {
      return it->sent_ns;
    }
  }
  return std::nullopt;
}

void ScanStream::handle_reply(const ScipResponse& reply) {
  const auto sent_ns = match_sent(reply);
  if (!sent_ns) {
    ++counters_.unsolicited;
    if (is_scan_command(reply.command()) || streaming()) ++counters_.dropped_scans;
    problem("reply " + quote_bytes(reply.echo, 24) + " answers no command sent on this connection");
    return;
  }
  const auto command = reply.command();
  if (reply.status != "00" && reply.status != "99" && command != "SC") {
    ++counters_.sensor_errors;
    problem("sensor answered " + quote_bytes(reply.echo_body()) + " with status " + quote_bytes(reply.status) + ": " +
            std::string(status_meaning(command, reply.status)));
  }
  if (command == "QT" || command == "RS") {
    // The stream (if any) has stopped: its data replies no longer match.
    std::erase_if(sent_, [](const SentCommand& s) { return is_streaming_scan(s.echo); });
  } else if (command == "PP" && reply.status == "00") {
    auto parsed = parse_parameters(reply);
    if (parsed) {
      parameters_ = std::move(parsed).value();
      clock_.set_scan_period(parameters_->geometry(0).scan_period_ns);
    } else {
      problem("PP reply rejected: " + parsed.error_text());
    }
  } else if (command == "TM") {
    handle_time_reply(reply, *sent_ns);
  } else if (is_scan_command(command)) {
    handle_scan_reply(reply);
  }
  if (observe_reply_) observe_reply_(reply);
}

void ScanStream::handle_time_reply(const ScipResponse& reply, std::int64_t sent_ns) {
  const auto body = reply.echo_body();
  if (body == "TM0" && (reply.status == "00" || reply.status == "02")) {
    time_adjust_mode_ = true;
  } else if (body == "TM1" && reply.status == "00" && time_adjust_mode_) {
    if (reply.lines.size() != 1) {
      problem("TM1 reply has " + std::to_string(reply.lines.size()) + " data lines, expected 1");
      return;
    }
    const auto stamp = verify_data_line(reply.lines[0]);
    const auto device_ms = stamp && stamp->size() == 4 ? decode_value(*stamp) : std::nullopt;
    if (!device_ms) {
      problem("TM1 reply has a bad time line " + quote_bytes(reply.lines[0]));
      return;
    }
    clock_.add_sync_sample(sent_ns, reply.received_ns, *device_ms);
  } else if (body == "TM2") {
    time_adjust_mode_ = false;
    clock_.finish_sync();
  }
}

void ScanStream::handle_scan_reply(const ScipResponse& reply) {
  const bool has_data = reply.command()[0] == 'M' ? reply.status == "99" : reply.status == "00";
  if (!has_data) {
    if (reply.status != "00") ++counters_.dropped_scans;  // an error status where a scan was due
    return;                                                 // "00" on M*: the command's acknowledgement
  }
  const auto request = parse_scan_echo(reply.echo_body());
  if (!request) {
    ++counters_.dropped_scans;
    problem("scan echo " + quote_bytes(reply.echo) + " is malformed");
    return;
  }
  if (!parameters_) {
    ++counters_.dropped_scans;
    problem("scan received before the sensor parameters (PP)");
    return;
  }
  if (const auto decoded = decode_scan(reply, *request, decoded_); !decoded) {
    ++counters_.dropped_scans;
    problem(decoded.error_text());
    return;
  }
  if (time_adjust_mode_) clock_.finish_sync();  // a stream without TM2: use the samples taken

  const auto stamp = clock_.on_scan(decoded_.timestamp_ms, reply.received_ns);
  scan_.seq = counters_.scans;
  scan_.device_ms = stamp.device_ms;
  scan_.host_ns = stamp.host_ns;
  scan_.received_ns = reply.received_ns;
  scan_.geometry = parameters_->geometry(request->start_step);
  scan_.geometry.cluster = request->cluster;
  scan_.ranges_mm.swap(decoded_.ranges_mm);
  scan_.intensities.swap(decoded_.intensities);
  ++counters_.scans;
  on_scan_(scan_);
}

}  // namespace ugvwatch::hokuyo
