// camera.backend = "replay": a recording's frames delivered as a camera would send them now,
// paced by their recorded arrival, over and over; a recording that is not there is a camera that
// is down and looked for again.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>

#include "camera/frame_log.hpp"
#include "support/temp_dir.hpp"
#include "support/wait_for.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/replay/recorded_camera.hpp"
#include "ugvwatch/replay/recording_writer.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

constexpr int kRecordedWidth = 16, kRecordedHeight = 8;
constexpr std::int64_t kInterval = 100'000'000;       // 10 fps as recorded
constexpr std::int64_t kExposureToArrival = 5'000'000;
// Recorded seqs: 5 is missing (a frame the camera lost when it was recorded).
const std::vector<std::uint64_t> kSeqs = {0, 1, 2, 3, 4, 6, 7, 8, 9};

// Frames whose first 8 bytes are their recorded seq, arriving kInterval apart by seq.
void write_recording(const fs::path& dir) {
  replay::Manifest manifest;
  manifest.node = "recorded-camera-test";
  replay::RecordingOptions options;
  options.laser = false;
  auto writer = replay::RecordingWriter::create(dir, manifest, options);
  REQUIRE(writer.ok());
  for (const auto seq : kSeqs) {
    std::vector<std::uint8_t> pixels(kRecordedWidth * kRecordedHeight, static_cast<std::uint8_t>(seq * 11));
    std::memcpy(pixels.data(), &seq, sizeof seq);
    const std::int64_t received = 1'000'000'000 + static_cast<std::int64_t>(seq) * kInterval;
    replay::FrameHeader h{seq,
                          received - kExposureToArrival,
                          received,
                          kRecordedWidth,
                          kRecordedHeight,
                          replay::PixelFormat::mono8,
                          kRecordedWidth};
    REQUIRE(writer->append_frame(h, std::as_bytes(std::span(pixels))).ok());
  }
  REQUIRE(writer->close().ok());
}

std::uint64_t burned_in(const Frame& f) {
  std::uint64_t seq = 0;
  std::memcpy(&seq, f.pixels.data(), sizeof seq);
  return seq;
}

}  // namespace

TEST_CASE("recorded camera: frames paced by their recorded arrival, stamped now, and again from the start",
          "[camera][recording]") {
  const testing::TempDir dir;
  write_recording(dir / "rec");
  testing::FrameLog log;
  const auto started = realtime_ns();
  auto camera = replay::make_recorded_camera(dir / "rec", 1.0, 500ms, log.callbacks());
  camera->start();
  // A pass and a half.
  REQUIRE(testing::wait_for([&] { return log.frame_count() >= kSeqs.size() + 4; }, 10s));
  camera->stop();
  const auto frames = log.frames();
  const auto counters = camera->counters();

  CHECK(camera->backend() == "replay");
  REQUIRE(frames.size() >= kSeqs.size() + 4);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    INFO("frame " << i);
    CHECK(f.width == kRecordedWidth);
    CHECK(f.height == kRecordedHeight);
    CHECK(burned_in(f) == kSeqs[i % kSeqs.size()]);  // the recording's order, over and over
    CHECK(f.received_ns >= started);
    CHECK(f.host_ns == f.received_ns - kExposureToArrival);
    if (i > 0) CHECK(f.seq > frames[i - 1].seq);  // the driver's count goes on across passes
  }
  // Never before its time: each frame is due as long after the pass began (after `started`) as
  // after the first frame in the recording; a frame delivered late does not move the others.
  // (Measured from `started`, not from the frame before: that one may have been late itself.)
  for (std::size_t i = 1; i < kSeqs.size(); ++i) {
    const auto recorded = static_cast<std::int64_t>(kSeqs[i] - kSeqs[0]) * kInterval;
    CHECK(frames[i].received_ns - started >= recorded - 1'000'000);
  }
  // The second pass starts one frame interval after the first pass's last frame was due.
  const auto first_pass = static_cast<std::int64_t>(kSeqs.back() - kSeqs[0]) * kInterval;
  CHECK(frames[kSeqs.size()].received_ns - started >= first_pass + kInterval - 1'000'000);
  // The missing recorded frame is a frame lost, once per pass.
  CHECK(counters.dropped_frames >= 1);
  CHECK(frames[5].seq == frames[4].seq + 2);
  // Up once the first frame came, and never down again across the passes until stop().
  const auto states = log.states();
  const auto up = std::find_if(states.begin(), states.end(), [](const auto& s) { return s.first == SensorState::ok; });
  REQUIRE(up != states.end());
  REQUIRE(states.back().second == "camera stopped");
  for (auto it = up; it + 1 < states.end(); ++it) CHECK(it->first == SensorState::ok);
}

TEST_CASE("recorded camera: a recording that is not there is a camera that is down, until it is there",
          "[camera][recording][fault]") {
  const testing::TempDir dir;
  testing::FrameLog log;
  camera::CameraTiming timing;
  timing.backoff_min = 20ms;
  timing.backoff_max = 100ms;
  auto camera = replay::make_recorded_camera(dir / "rec", 1.0, 500ms, log.callbacks(), timing);
  camera->start();
  // "Down" comes at once ("opening the camera"); the first failed open says why.
  REQUIRE(testing::wait_for([&] { return camera->counters().open_failures >= 1; }, 5s));
  CHECK(log.last_state() == SensorState::down);
  CHECK_THAT(log.last_reason(), Catch::Contains("replay") && Catch::Contains((dir / "rec").string()));
  CHECK(log.frame_count() == 0);
  write_recording(dir / "rec");
  REQUIRE(testing::wait_for([&] { return log.frame_count() >= 2; }, 10s));
  CHECK(camera->state() == SensorState::ok);
  CHECK(camera->counters().open_failures >= 1);
  camera->stop();
}
