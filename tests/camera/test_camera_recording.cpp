// Camera frames through a recording: SimulatedCamera -> CameraRecorder -> RecordingWriter ->
// camera.rec -> CameraReplay gives the frames back exactly.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <map>

#include "camera/frame_log.hpp"
#include "support/temp_dir.hpp"
#include "support/wait_for.hpp"
#include "ugvwatch/camera/simulated_camera.hpp"
#include "ugvwatch/replay/camera_recorder.hpp"
#include "ugvwatch/replay/camera_replay.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

using ugvwatch::testing::TempDir;

constexpr int kWidth = 32, kHeight = 24, kStride = 40;

// A test pattern with the frame's seq in its first 8 pixels and row padding of its own.
void render_pattern(Frame& frame) {
  frame.width = kWidth;
  frame.height = kHeight;
  frame.stride = kStride;
  frame.pixels.resize(kStride * kHeight);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kStride; ++x) {
      frame.pixels[y * kStride + x] =
          x < kWidth ? static_cast<std::uint8_t>(frame.seq * 7 + x + 3 * y) : 0xAB;
    }
  }
  std::memcpy(frame.pixels.data(), &frame.seq, sizeof frame.seq);
}

replay::Manifest manifest() {
  replay::Manifest m;
  m.node = "camera-test";
  return m;
}

}  // namespace

TEST_CASE("camera: recorded simulated frames replay identically", "[camera][recording]") {
  TempDir dir;
  const fs::path recording = dir.path() / "rec";
  replay::RecordingOptions options;
  options.laser = false;
  auto writer = replay::RecordingWriter::create(recording, manifest(), options);
  REQUIRE(writer.ok());

  testing::FrameLog log;
  std::vector<Frame> delivered;
  {
    replay::CameraRecorder recorder(writer.value(), kStride * kHeight, 8);
    auto callbacks = log.callbacks();
    auto log_frame = callbacks.on_frame;
    callbacks.on_frame = [&](const Frame& f) {
      recorder.on_frame(f);
      log_frame(f);
    };
    camera::SimulatedCamera sim(
        250.0, [](std::int64_t, Frame& frame) { render_pattern(frame); }, callbacks);
    sim.start();
    REQUIRE(testing::wait_for([&] { return log.frame_count() >= 60; }, 20s));
    sim.stop();
    recorder.stop();
    delivered = log.frames();
    const auto c = recorder.counters();
    // What the writer could not keep up with is dropped and counted, never lost silently.
    CHECK(c.frames + c.queue_overflows == delivered.size());
    CHECK(c.write_failures == 0);
    INFO(recorder.last_error());
  }
  REQUIRE(writer->close().ok());

  auto replayed = replay::CameraReplay::open(recording);
  REQUIRE(replayed.ok());
  std::map<std::uint64_t, Frame> by_seq;
  for (const auto& f : delivered) by_seq[f.seq] = f;
  std::uint64_t count = 0;
  std::uint64_t previous_seq = 0;
  while (const Frame* frame = replayed->next_frame()) {
    INFO("seq " << frame->seq);
    REQUIRE(by_seq.count(frame->seq) == 1);
    CHECK(*frame == by_seq[frame->seq]);  // pixels, padding, size, stride, seq and both stamps
    std::uint64_t burned_in = 0;
    std::memcpy(&burned_in, frame->pixels.data(), sizeof burned_in);
    CHECK(burned_in == frame->seq);
    if (count > 0) CHECK(frame->seq > previous_seq);
    previous_seq = frame->seq;
    ++count;
  }
  CHECK(count >= 1);
  CHECK(replayed->counters().frames == count);
  CHECK(replayed->reader().issues().empty());
}

TEST_CASE("camera: replay converts frames stored in other pixel formats to mono8", "[camera][recording]") {
  TempDir dir;
  const fs::path recording = dir.path() / "rec";
  replay::RecordingOptions options;
  options.laser = false;
  {
    auto writer = replay::RecordingWriter::create(recording, manifest(), options);
    REQUIRE(writer.ok());
    // 2x2 mono16 little-endian: 0x1234, 0xABCD, 0x00FF, 0xFF00.
    const std::vector<std::uint8_t> mono16{0x34, 0x12, 0xCD, 0xAB, 0xFF, 0x00, 0x00, 0xFF};
    replay::FrameHeader h{7, 1000, 2000, 2, 2, replay::PixelFormat::mono16, 4};
    REQUIRE(writer->append_frame(h, std::as_bytes(std::span(mono16))).ok());
    // 2x1 YUYV: Y0 = 10, Y1 = 250.
    const std::vector<std::uint8_t> yuyv{10, 128, 250, 128};
    replay::FrameHeader y{8, 3000, 4000, 2, 1, replay::PixelFormat::yuyv, 4};
    REQUIRE(writer->append_frame(y, std::as_bytes(std::span(yuyv))).ok());
    REQUIRE(writer->close().ok());
  }
  auto replayed = replay::CameraReplay::open(recording);
  REQUIRE(replayed.ok());
  const Frame* first = replayed->next_frame();
  REQUIRE(first != nullptr);
  CHECK(first->seq == 7);
  CHECK(first->host_ns == 1000);
  CHECK(first->received_ns == 2000);
  CHECK(first->stride == 2);
  CHECK(first->pixels == std::vector<std::uint8_t>{0x12, 0xAB, 0x00, 0xFF});
  const Frame* second = replayed->next_frame();
  REQUIRE(second != nullptr);
  CHECK(second->seq == 8);
  CHECK(second->pixels == std::vector<std::uint8_t>{10, 250});
  CHECK(replayed->next_frame() == nullptr);
}

TEST_CASE("camera: a recording without a camera stream is refused by name", "[camera][recording]") {
  TempDir dir;
  const fs::path recording = dir.path() / "rec";
  replay::RecordingOptions options;
  options.camera = false;
  {
    auto writer = replay::RecordingWriter::create(recording, manifest(), options);
    REQUIRE(writer.ok());
    REQUIRE(writer->close().ok());
  }
  auto replayed = replay::CameraReplay::open(recording);
  REQUIRE_FALSE(replayed.ok());
  CHECK_THAT(replayed.error().message, Catch::Contains("no camera stream"));
}
