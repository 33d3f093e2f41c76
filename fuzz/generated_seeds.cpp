// Seeds with checksums and CRCs, built with the SCIP codec and the recording framing rather than
// kept as opaque files: what a UTM-30LX-EW answers to the driver's handshake and stream, and small
// recordings of such a conversation and of frames in every pixel format.
#include <array>
#include <cstdint>
#include <string>

#include "fuzz_targets.hpp"
#include "record_framing.hpp"
#include "ugvwatch/hokuyo/scip_codec.hpp"

namespace ugvwatch::fuzz {

namespace {

using hokuyo::encode_value;
using hokuyo::scip_checksum;

std::string with_checksum(std::string_view line) {
  return std::string(line) + scip_checksum(line);
}

// echo LF status+checksum LF lines LF.
std::string reply(std::string_view echo, std::string_view status,
                  const std::vector<std::string>& lines = {}) {
  std::string out = std::string(echo) + "\n" + with_checksum(status) + "\n";
  for (const auto& line : lines) out += line + "\n";
  return out + "\n";
}

std::string info_line(std::string_view key, std::string_view value) {
  const std::string body = std::string(key) + ":" + std::string(value);
  return body + ";" + scip_checksum(body);
}

std::string parameters_reply() {
  return reply("PP;fz", "00",
               {info_line("MODL", "UTM-30LX-EW"), info_line("DMIN", "23"), info_line("DMAX", "60000"),
                info_line("ARES", "1440"), info_line("AMIN", "0"), info_line("AMAX", "1080"),
                info_line("AFRT", "540"), info_line("SCAN", "2400")});
}

std::string time_reply(std::uint32_t device_ms) {
  std::string stamp;
  encode_value(device_ms, 4, stamp);
  return reply("TM1;fz", "00", {with_checksum(stamp)});
}

// The handshake's answers, as the driver expects them (scip_handshake.cpp), before the scan command.
std::string handshake_replies() {
  return "SCIP2.0\n0\n\n" + reply("QT;fz", "00") +
         reply("VV;fz", "00",
               {info_line("VEND", "Hokuyo Automatic Co.,Ltd."), info_line("PROD", "UTM-30LX-EW"),
                info_line("FIRM", "1.1.3"), info_line("PROT", "SCIP 2.0")}) +
         parameters_reply() + reply("II;fz", "00", {info_line("STAT", "Sensor works well.")}) +
         reply("TM0;fz", "00") + time_reply(123'456) + time_reply(123'457) + reply("TM2;fz", "00") +
         reply("BM;fz", "00");
}

struct ScanShape {
  std::string_view echo;
  int values;
  int width;  // characters per value
  bool intensities;
};

// A data reply: timestamp, then the values in lines of at most 64 characters plus checksum. Ranges
// follow a room-like profile with a few SCIP error codes (values below 23).
std::string scan_reply(const ScanShape& shape, std::uint32_t device_ms) {
  std::vector<std::string> lines;
  std::string stamp;
  encode_value(device_ms, 4, stamp);
  lines.push_back(with_checksum(stamp));
  std::string data;
  const std::uint32_t limit = (1u << (6 * shape.width)) - 1;
  for (int i = 0; i < shape.values; ++i) {
    std::uint32_t range = i % 97 == 13 ? 7u : static_cast<std::uint32_t>(800 + (i * 37) % 4000);
    encode_value(std::min(range, limit), shape.width, data);
    if (shape.intensities) encode_value(static_cast<std::uint32_t>(1000 + i * 11) % limit, shape.width, data);
  }
  for (std::size_t at = 0; at < data.size(); at += 64) lines.push_back(with_checksum(data.substr(at, 64)));
  const bool streaming = shape.echo[0] == 'M';
  return reply(shape.echo, streaming ? "99" : "00", lines);
}

// Mirrors the commands of scan_stream_target.cpp, in the same order (byte 0 of a seed picks one).
constexpr std::array<ScanShape, 8> kShapes = {{
    {"MD0000108001000;fz", 1081, 3, false},
    {"ME0500054001000;fz", 41, 3, true},
    {"MD0044072503000;fz", 228, 3, false},
    {"MS0000076802000;fz", 385, 2, false},
    {"GD0000108001;fz", 1081, 3, false},
    {"GE0540055000;fz", 11, 3, true},
    {"GS0100020010;fz", 11, 2, false},
    {"MD0540054000000", 1, 3, false},
}};

std::string conversation(const ScanShape& shape) {
  std::string out = handshake_replies();
  if (shape.echo[0] == 'M') {
    out += reply(shape.echo, "00");  // a streaming command is acknowledged before its data
    out += scan_reply(shape, 200'000) + scan_reply(shape, 200'025);
  } else {
    out += scan_reply(shape, 200'000);
  }
  return out;
}

std::vector<std::uint8_t> bytes_of(std::string_view text) {
  return {text.begin(), text.end()};
}

std::vector<Seed> scan_stream_seeds() {
  // Byte 1: fragments of 1 byte, of up to 256 bytes with reconnections, whole, of up to 16 bytes.
  constexpr std::string_view kFragmentation = "@FCA";
  std::vector<Seed> seeds;
  for (std::size_t i = 0; i < kShapes.size(); ++i) {
    std::string input{static_cast<char>('0' + i), kFragmentation[i % kFragmentation.size()]};
    input += conversation(kShapes[i]);
    seeds.push_back({"generated-" + std::string(kShapes[i].echo.substr(0, 2)) + "-" + std::to_string(i),
                     bytes_of(input)});
  }
  return seeds;
}

std::vector<Seed> scip_reply_seeds() {
  std::vector<Seed> seeds;
  seeds.push_back({"generated-handshake", bytes_of(handshake_replies())});
  seeds.push_back({"generated-md-scan", bytes_of(parameters_reply() + scan_reply(kShapes[0], 42))});
  seeds.push_back({"generated-me-scan", bytes_of(scan_reply(kShapes[1], 43) + scan_reply(kShapes[5], 44))});
  seeds.push_back(
      {"generated-ms-gs-scan", bytes_of(scan_reply(kShapes[3], 45) + scan_reply(kShapes[6], 46))});
  // Some firmware and terminal tools end lines with CR LF.
  std::string crlf;
  for (const char c : reply("TM1;fz", "00", {with_checksum("0123")}))
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  seeds.push_back({"generated-crlf", bytes_of(crlf)});
  return seeds;
}

constexpr std::int64_t kStartNs = 1'765'700'000'000'000'000;

// A recorded connection: opened, the handshake and MD command sent, the replies received in pieces
// of uneven size, closed.
std::vector<std::uint8_t> laser_records() {
  std::vector<std::uint8_t> out;
  framing::append_record(out, 3, kStartNs, "tcp://192.168.0.10:10940");
  const std::string sent =
      "SCIP2.0\nQT;fz\nVV;fz\nPP;fz\nII;fz\nTM0;fz\nTM1;fz\nTM2;fz\nBM;fz\nMD0540054000000\n";
  framing::append_record(out, 2, kStartNs + 1'000, sent);
  const ScanShape single = kShapes[7];
  const std::string received = handshake_replies() + reply(single.echo, "00") + scan_reply(single, 300'000) +
                               scan_reply(single, 300'025) + scan_reply(single, 300'050);
  std::int64_t t = kStartNs + 2'000'000;
  for (std::size_t at = 0, piece = 1; at < received.size(); at += piece, piece = piece * 3 % 197 + 1) {
    framing::append_record(out, 1, t, std::string_view(received).substr(at, piece));
    t += 1'000'000;
  }
  framing::append_record(out, 4, t, "end of recording");
  return out;
}

// One small frame in every pixel format of the format (4x3 pixels, padded rows for mono8).
std::vector<std::uint8_t> camera_records() {
  struct Format {
    std::array<char, 4> fourcc;
    std::uint32_t bytes_per_pixel;
  };
  constexpr std::array<Format, 9> kFormats = {{{{'G', 'R', 'E', 'Y'}, 1},
                                               {{'Y', '1', '6', ' '}, 2},
                                               {{'R', 'G', 'G', 'B'}, 1},
                                               {{'B', 'A', '8', '1'}, 1},
                                               {{'G', 'B', 'R', 'G'}, 1},
                                               {{'G', 'R', 'B', 'G'}, 1},
                                               {{'R', 'G', 'B', '3'}, 3},
                                               {{'B', 'G', 'R', '3'}, 3},
                                               {{'Y', 'U', 'Y', 'V'}, 2}}};
  std::vector<std::uint8_t> out;
  std::uint64_t sequence = 0;
  for (const auto& format : kFormats) {
    constexpr std::uint32_t kWidth = 4;
    constexpr std::uint32_t kHeight = 3;
    const std::uint32_t stride = kWidth * format.bytes_per_pixel + (format.bytes_per_pixel == 1 ? 2 : 0);
    std::vector<std::uint8_t> payload;
    framing::put_le(payload, sequence, 8);
    framing::put_le(
        payload, static_cast<std::uint64_t>(kStartNs + static_cast<std::int64_t>(sequence) * 16'000'000), 8);
    framing::put_le(payload, kWidth, 4);
    framing::put_le(payload, kHeight, 4);
    payload.insert(payload.end(), format.fourcc.begin(), format.fourcc.end());
    framing::put_le(payload, stride, 4);
    for (std::uint32_t i = 0; i < stride * kHeight; ++i)
      payload.push_back(static_cast<std::uint8_t>(i * 29 + sequence));
    framing::append_record(out, 0x10, kStartNs + static_cast<std::int64_t>(sequence) * 16'000'000 + 5'000'000,
                           payload);
    ++sequence;
  }
  return out;
}

std::vector<Seed> recording_seeds() {
  // Byte 0: bit 0 repair CRCs, bit 1 camera stream, bit 2 own file header (recording_target.cpp).
  const auto with_flags = [](std::uint8_t flags, const std::vector<std::uint8_t>& body) {
    std::vector<std::uint8_t> input{flags};
    input.insert(input.end(), body.begin(), body.end());
    return input;
  };
  auto laser_file = framing::file_header(1);
  const auto laser = laser_records();
  laser_file.insert(laser_file.end(), laser.begin(), laser.end());
  const auto camera = camera_records();
  return {
      {"generated-laser", with_flags(0, laser)},
      {"generated-laser-repaired", with_flags(1, laser)},
      {"generated-laser-own-header", with_flags(4, laser_file)},
      {"generated-camera", with_flags(2, camera)},
      {"generated-camera-repaired", with_flags(3, camera)},
  };
}

}  // namespace

std::vector<Seed> generated_seeds(std::string_view target) {
  if (target == "scan_stream") return scan_stream_seeds();
  if (target == "scip_replies") return scip_reply_seeds();
  if (target == "recording") return recording_seeds();
  return {};  // the text formats keep their seeds as files
}

}  // namespace ugvwatch::fuzz
