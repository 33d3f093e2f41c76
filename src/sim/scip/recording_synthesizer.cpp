#include "ugvwatch/sim/recording_synthesizer.hpp"

#include <cmath>
#include <cstdio>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "ugvwatch/replay/recording_writer.hpp"
#include "ugvwatch/sim/scene_scan_source.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"
#include "ugvwatch/sim/scip_replies.hpp"

namespace ugvwatch::sim {

namespace {

std::span<const std::byte> bytes_of(std::string_view text) {
  return std::as_bytes(std::span<const char>(text.data(), text.size()));
}

}  // namespace

replay::Result<SynthesisCounts> synthesize_recording(const std::filesystem::path& dir, const SynthesisOptions& options) {
  replay::Manifest manifest;
  manifest.node = options.node;
  manifest.created_ns = options.start_ns;
  try {
    validate(options.sensor);
  } catch (const std::invalid_argument& e) {
    return replay::Error{e.what()};
  }
  manifest.sources["laser"] = !options.source_description.empty()
                                  ? options.source_description
                                  : "simulated " + options.sensor.model + ", scene " +
                                        std::string(to_string(options.scene)) + ", seed " + std::to_string(options.seed);
  replay::RecordingOptions recording_options;
  recording_options.camera = static_cast<bool>(options.render_frame);
  if (recording_options.camera) {
    if (!(options.camera_fps > 0.0 && std::isfinite(options.camera_fps))) {
      return replay::Error{"camera_fps must be positive and finite, got " + std::to_string(options.camera_fps)};
    }
    manifest.sources["camera"] = std::string("simulated camera of the same scene, ") +
                                 std::to_string(options.camera_fps) + " fps";
  }
  recording_options.sync_interval = std::chrono::seconds(10);
  auto writer = replay::RecordingWriter::create(dir, manifest, recording_options);
  if (!writer) return writer.error();

  std::int64_t t = options.start_ns;
  replay::Status status;
  const auto event = [&](replay::LaserEventType type, std::string_view text) {
    if (status.ok()) status = writer->append_laser(type, t, bytes_of(text));
  };
  // One command and its reply, 1 ms apart, as on a quiet Ethernet link.
  const auto exchange = [&](std::string_view command, const std::string& reply) {
    event(replay::LaserEventType::sent, command);
    t += 1'000'000;
    event(replay::LaserEventType::received, reply);
    t += 200'000;
  };

  // The device clock starts at 0 when the session starts and runs at host speed.
  const auto device_ms = [&](std::int64_t host_ns) {
    return static_cast<std::uint32_t>(((host_ns - options.start_ns) / 1'000'000) & 0xFFFFFF);
  };
  const auto& sensor = options.sensor;
  char stream_body[32];
  std::snprintf(stream_body, sizeof stream_body, "MD%04d%04d01000", sensor.first_step, sensor.last_step);
  const std::string stream_echo = std::string(stream_body) + ";u1";

  event(replay::LaserEventType::connected, "simulated:10940");
  exchange("SCIP2.0\n", "SCIP2.0\n0\n\n");
  exchange("QT;u1\n", status_reply("QT;u1", "00"));
  exchange("VV;u1\n", info_reply("VV;u1", version_fields(sensor)));
  exchange("PP;u1\n", info_reply("PP;u1", parameter_fields(sensor)));
  exchange("TM0;u1\n", status_reply("TM0;u1", "00"));
  for (int i = 0; i < 10; ++i) {
    event(replay::LaserEventType::sent, "TM1;u1\n");
    const auto sent = t;
    t += 1'000'000;
    event(replay::LaserEventType::received, time_reply("TM1;u1", device_ms(sent + 500'000)));
    t += 200'000;
  }
  exchange("TM2;u1\n", status_reply("TM2;u1", "00"));
  exchange("BM;u1\n", status_reply("BM;u1", "00"));
  exchange(stream_echo + "\n", status_reply(stream_echo, "00"));

  const auto period = scan_period_ns(sensor);
  std::vector<std::uint32_t> ranges(step_count(sensor));
  std::vector<std::uint32_t> intensities(step_count(sensor));
  const auto first = static_cast<std::size_t>(sensor.first_step);
  const auto values = static_cast<std::size_t>(sensor.last_step - sensor.first_step + 1);
  const auto scans = static_cast<std::uint64_t>(std::floor(options.seconds * 1e9 / static_cast<double>(period)));
  // Scans start on the next device period boundary; each reply arrives when its scan is complete.
  const auto first_start = options.start_ns + ((t - options.start_ns) / period + 1) * period;
  // A scene's time runs from the session start, as the camera frames' do.
  const std::shared_ptr<ScanSource> source =
      options.source ? options.source
                     : std::make_shared<SceneScanSource>(options.scene, options.seed, sensor,
                                                         first_start - options.start_ns);
  std::string reply;
  std::uint64_t written = 0;
  for (std::uint64_t k = 0; k < scans && status.ok(); ++k) {
    const auto start = first_start + static_cast<std::int64_t>(k) * period;
    if (!source->fill(k, ranges, intensities)) break;
    reply.clear();
    append_scan_reply(reply, stream_echo, "99", device_ms(start),
                      std::span<const std::uint32_t>(ranges).subspan(first, values),
                      std::span<const std::uint32_t>(intensities).subspan(first, values), {3, false});
    t = start + period + 300'000;
    event(replay::LaserEventType::received, reply);
    ++written;
  }
  exchange("QT;u1\n", status_reply("QT;u1", "00"));
  event(replay::LaserEventType::disconnected, "driver stopped");
  if (!status.ok()) return status.error();

  SynthesisCounts counts{written, 0};
  if (options.render_frame) {
    // Frames over the same span as the scans, each complete (and stamped received) a fixed
    // exposure-plus-transfer delay after the middle of its exposure, as a GigE camera delivers them.
    constexpr std::int64_t kExposureToReceivedNs = 8'000'000;
    const auto frame_period = static_cast<std::int64_t>(std::llround(1e9 / options.camera_fps));
    const auto end = first_start + static_cast<std::int64_t>(written) * period;
    Frame frame;
    for (std::int64_t exposure = first_start; exposure < end && status.ok(); exposure += frame_period) {
      frame.seq = counts.frames;
      frame.host_ns = exposure;
      frame.received_ns = exposure + kExposureToReceivedNs;
      options.render_frame(exposure - options.start_ns, frame);
      replay::FrameHeader header;
      header.sequence = frame.seq;
      header.exposure_ns = frame.host_ns;
      header.received_ns = frame.received_ns;
      header.width = static_cast<std::uint32_t>(frame.width);
      header.height = static_cast<std::uint32_t>(frame.height);
      header.format = replay::PixelFormat::mono8;
      header.stride = static_cast<std::uint32_t>(frame.stride);
      status = writer->append_frame(header, std::as_bytes(std::span<const std::uint8_t>(frame.pixels)));
      ++counts.frames;
    }
    if (!status.ok()) return status.error();
  }
  if (const auto closed = writer->close(); !closed.ok()) return closed.error();
  return counts;
}

}  // namespace ugvwatch::sim
