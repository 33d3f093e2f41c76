// A synthesized recording with camera frames reads back through the same replay classes the
// daemon uses: every frame in order, with its stamps and pixels, beside the laser session.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "support/temp_dir.hpp"
#include "ugvwatch/replay/camera_replay.hpp"
#include "ugvwatch/replay/laser_replay.hpp"
#include "ugvwatch/sim/recording_synthesizer.hpp"

using namespace ugvwatch;
namespace fs = std::filesystem;

namespace {

using ugvwatch::testing::TempDir;

// A frame whose pixels tell the scene time they were drawn for (row-major ramp plus the time).
void draw(std::int64_t scene_ns, Frame& frame) {
  frame.width = 16;
  frame.height = 8;
  frame.stride = 16;
  frame.pixels.resize(128);
  const auto base = static_cast<std::uint8_t>((scene_ns / 1'000'000) % 251);
  for (std::size_t i = 0; i < frame.pixels.size(); ++i) frame.pixels[i] = static_cast<std::uint8_t>(base + i);
}

}  // namespace

TEST_CASE("sim: a synthesized recording with camera frames replays every frame in order", "[sim][camera][replay]") {
  const TempDir dir;
  sim::SynthesisOptions options;
  options.scene = sim::ScenarioKind::gym_static;
  options.seconds = 2.0;
  options.camera_fps = 30.0;
  std::vector<std::int64_t> drawn;
  options.render_frame = [&](std::int64_t scene_ns, Frame& frame) {
    drawn.push_back(scene_ns);
    draw(scene_ns, frame);
  };
  const auto written = sim::synthesize_recording(dir.path(), options);
  REQUIRE(written);
  CHECK(written.value().scans == 80);  // 2 s at 40 Hz
  // The frames span the scans: 2 s at 30 fps, one period apart.
  const std::int64_t period = std::llround(1e9 / 30.0);
  CHECK(written.value().frames == drawn.size());
  CHECK(written.value().frames == static_cast<std::uint64_t>((2'000'000'000 + period - 1) / period));
  for (std::size_t i = 1; i < drawn.size(); ++i) CHECK(drawn[i] - drawn[i - 1] == period);

  auto replay = replay::CameraReplay::open(dir.path());
  REQUIRE(replay);
  std::size_t k = 0;
  while (const Frame* f = replay.value().next_frame()) {
    REQUIRE(k < drawn.size());
    CHECK(f->seq == k);
    CHECK(f->host_ns == options.start_ns + drawn[k]);
    CHECK(f->received_ns > f->host_ns);
    Frame expected;
    draw(drawn[k], expected);
    CHECK(f->width == expected.width);
    CHECK(f->height == expected.height);
    CHECK(f->pixels == expected.pixels);
    ++k;
  }
  CHECK(k == drawn.size());
  CHECK(replay.value().counters().frames == drawn.size());

  // The laser half is intact beside it.
  auto laser = replay::LaserReplay::open(dir.path());
  REQUIRE(laser);
  std::uint64_t scans = 0;
  while (laser.value().next_scan()) ++scans;
  CHECK(scans == 80);
}

TEST_CASE("sim: without a render function the recording is laser-only", "[sim][replay]") {
  const TempDir dir;
  sim::SynthesisOptions options;
  options.seconds = 0.5;
  const auto written = sim::synthesize_recording(dir.path(), options);
  REQUIRE(written);
  CHECK(written.value().frames == 0);
  CHECK_FALSE(replay::CameraReplay::open(dir.path()));
}

TEST_CASE("sim: a camera rate that is not positive is refused, naming it", "[sim][replay]") {
  const TempDir dir;
  sim::SynthesisOptions options;
  options.seconds = 0.5;
  options.camera_fps = 0.0;
  options.render_frame = draw;
  const auto written = sim::synthesize_recording(dir.path(), options);
  REQUIRE_FALSE(written);
  CHECK_THAT(written.error().message, Catch::Contains("camera_fps"));
}
