#include <catch2/catch.hpp>

#include "camera/frame_log.hpp"
#include "support/wait_for.hpp"
#include "ugvwatch/camera/simulated_camera.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

TEST_CASE("camera: the simulated camera renders numbered, stamped frames on its own thread",
          "[camera][sim]") {
  testing::FrameLog log;
  std::vector<std::int64_t> exposures;  // written on the camera thread only, read after stop()
  camera::SimulatedCamera sim(
      200.0,
      [&](std::int64_t exposure_ns, Frame& frame) {
        exposures.push_back(exposure_ns);
        frame.width = 8;
        frame.height = 4;
        frame.stride = 8;
        frame.pixels.assign(32, static_cast<std::uint8_t>(frame.seq % 256));
      },
      log.callbacks());
  CHECK(sim.state() == SensorState::down);
  sim.start();
  REQUIRE(testing::wait_for([&] { return log.frame_count() >= 20; }, 10s));
  CHECK(sim.state() == SensorState::ok);
  sim.stop();
  CHECK(sim.state() == SensorState::down);

  const auto frames = log.frames();
  REQUIRE(frames.size() == exposures.size());
  CHECK(sim.counters().frames == frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    CHECK(frames[i].seq == i);
    CHECK(frames[i].host_ns == exposures[i]);
    CHECK(frames[i].received_ns >= frames[i].host_ns);
    CHECK(frames[i].pixels == std::vector<std::uint8_t>(32, static_cast<std::uint8_t>(i)));
    if (i > 0) CHECK(frames[i].host_ns > frames[i - 1].host_ns);
  }
  const auto states = log.states();
  REQUIRE(states.size() == 2);
  CHECK(states[0].first == SensorState::ok);
  CHECK(states[1].first == SensorState::down);
}
