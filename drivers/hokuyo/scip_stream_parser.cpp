#include "ugvwatch/hokuyo/scip_stream_parser.hpp"

#include <utility>

#include "ugvwatch/hokuyo/scip_codec.hpp"
#include "ugvwatch/common/escape.hpp"

namespace ugvwatch::hokuyo {

std::string ScipResponse::tag() const {
  const auto pos = echo.find(';');
  return pos == std::string::npos ? std::string() : echo.substr(pos + 1);
}

std::string ScipResponse::echo_body() const {
  const auto pos = echo.find(';');
  return pos == std::string::npos ? echo : echo.substr(0, pos);
}

ScipStreamParser::ScipStreamParser(ReplyHandler on_reply, ErrorHandler on_error)
    : on_reply_(std::move(on_reply)), on_error_(std::move(on_error)) {
  line_.reserve(kMaxLineLength);
}

void ScipStreamParser::reset() {
  line_.clear();
  reply_.echo.clear();
  reply_.status.clear();
  reply_.lines.clear();
  lines_in_reply_ = 0;
  line_overflowed_ = false;
  reply_poisoned_ = false;
}

void ScipStreamParser::feed(std::span<const char> bytes, std::int64_t received_ns) {
  for (const char c : bytes) {
    if (c == '\n') {
      end_line(received_ns);
    } else if (line_.size() < kMaxLineLength) {
      line_.push_back(c);
    } else {
      line_overflowed_ = true;
    }
  }
}

void ScipStreamParser::end_line(std::int64_t received_ns) {
  // Some firmware and terminal tools terminate lines with CR LF.
  if (!line_.empty() && line_.back() == '\r') line_.pop_back();

  if (line_overflowed_) {
    ++counters_.overlong_lines;
    line_overflowed_ = false;
    line_.clear();
    if (!reply_poisoned_) {
      reply_poisoned_ = true;
      poison_reason_ = "line longer than " + std::to_string(kMaxLineLength) + " bytes";
    }
    ++lines_in_reply_;
    return;
  }
  if (line_.empty()) {
    if (lines_in_reply_ > 0) end_reply(received_ns);
    return;
  }

  if (lines_in_reply_ == 0) {
    reply_.echo.assign(line_);
  } else if (lines_in_reply_ == 1) {
    // Status: two characters and a checksum; a lone character (legacy "SCIP2.0" reply) has none.
    if (line_.size() == 3) {
      if (scip_checksum(std::string_view(line_).substr(0, 2)) != line_[2] && !reply_poisoned_) {
        reply_poisoned_ = true;
        poison_reason_ = "bad checksum on status line " + quote_bytes(line_);
      }
      reply_.status.assign(line_, 0, 2);
    } else if (line_.size() <= 2) {
      reply_.status.assign(line_);
    } else if (!reply_poisoned_) {
      reply_poisoned_ = true;
      poison_reason_ = "status line " + quote_bytes(line_, 16) + " has " + std::to_string(line_.size()) +
                       " characters";
    }
  } else {
    // Reuse the line strings across replies: no allocation once the vector has grown.
    const auto index = static_cast<std::size_t>(lines_in_reply_ - 2);
    if (index < reply_.lines.size()) {
      reply_.lines[index].assign(line_);
    } else {
      reply_.lines.push_back(line_);
    }
  }
  ++lines_in_reply_;
  line_.clear();
}

void ScipStreamParser::end_reply(std::int64_t received_ns) {
  const auto data_lines = lines_in_reply_ > 2 ? static_cast<std::size_t>(lines_in_reply_ - 2) : 0;
  reply_.lines.resize(data_lines);
  if (reply_poisoned_) {
    drop(poison_reason_);
  } else if (lines_in_reply_ < 2) {
    drop("reply " + quote_bytes(reply_.echo, 20) + " has no status line");
  } else if (reply_.echo.size() < 2) {
    drop("reply echo " + quote_bytes(reply_.echo) + " is too short to name a command");
  } else {
    reply_.received_ns = received_ns;
    ++counters_.replies;
    on_reply_(reply_);
  }
  lines_in_reply_ = 0;
  reply_poisoned_ = false;
}

void ScipStreamParser::drop(std::string_view reason) {
  ++counters_.malformed_replies;
  if (on_error_) on_error_(reason);
}

}  // namespace ugvwatch::hokuyo
