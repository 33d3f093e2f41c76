// The driver loop shared by the live backends, against a scripted backend whose camera can be
// absent, stream, go silent, lose frames or vanish on command.
#include <catch2/catch.hpp>
#include <mutex>
#include <thread>

#include "camera/frame_log.hpp"
#include "support/wait_for.hpp"
#include "threaded_camera.hpp"

using namespace ugvwatch;
using namespace ugvwatch::camera;
using namespace std::chrono_literals;
using testing::wait_for;

namespace {

struct Script {
  std::mutex mutex;
  bool present = false;
  bool streaming = true;
  bool vanish = false;
  std::uint64_t drop_next = 0;
  int open_attempts = 0;
  int opens = 0;
};

class ScriptedCamera final : public OpenCamera {
 public:
  explicit ScriptedCamera(Script& script) : script_(script) {}
  GrabResult grab(std::chrono::milliseconds timeout, Frame& frame) override {
    std::this_thread::sleep_for(5ms);
    GrabResult result;
    std::lock_guard lock(script_.mutex);
    if (script_.vanish) {
      script_.vanish = false;
      script_.present = false;
      result.kind = GrabResult::Kind::lost;
      result.reason = "scripted: camera 'x' unplugged";
      return result;
    }
    if (!script_.streaming) {
      std::this_thread::sleep_for(timeout);
      return result;
    }
    frame.width = 4;
    frame.height = 2;
    frame.stride = 4;
    frame.pixels.assign(8, 1);
    frame.host_ns = 1;
    frame.received_ns = 2;
    result.kind = GrabResult::Kind::frame;
    result.dropped = std::exchange(script_.drop_next, 0);
    return result;
  }

 private:
  Script& script_;
};

class ScriptedBackend final : public CameraBackend {
 public:
  explicit ScriptedBackend(Script& script) : script_(script) {}
  [[nodiscard]] std::string_view name() const override { return "scripted"; }
  Result<std::unique_ptr<OpenCamera>> open(const std::atomic<bool>&) override {
    std::lock_guard lock(script_.mutex);
    ++script_.open_attempts;
    if (!script_.present) return error_message("scripted: no camera 'x' found");
    ++script_.opens;
    return std::unique_ptr<OpenCamera>(std::make_unique<ScriptedCamera>(script_));
  }

 private:
  Script& script_;
};

CameraTiming fast_timing() {
  CameraTiming t;
  t.grab_timeout = 20ms;
  t.lost_after = 400ms;
  t.backoff_min = 10ms;
  t.backoff_max = 40ms;
  return t;
}

template <typename F>
void with(Script& s, F&& f) {
  std::lock_guard lock(s.mutex);
  f();
}

}  // namespace

TEST_CASE("camera: an absent camera is down and retried until it appears", "[camera][driver]") {
  Script script;
  testing::FrameLog log;
  ThreadedCamera camera(std::make_unique<ScriptedBackend>(script), log.callbacks(), 100ms, fast_timing());
  camera.start();
  REQUIRE(wait_for([&] { return camera.counters().open_failures >= 3; }, 10s));
  CHECK(camera.state() == SensorState::down);
  CHECK(log.last_state() == SensorState::down);
  CHECK_THAT(log.last_reason(), Catch::Contains("scripted: no camera 'x' found"));
  CHECK(log.frame_count() == 0);

  with(script, [&] { script.present = true; });
  REQUIRE(wait_for([&] { return log.frame_count() >= 5; }, 10s));
  CHECK(camera.state() == SensorState::ok);
  CHECK(camera.counters().reconnects == 0);  // the first successful open is no reconnect
  camera.stop();
  CHECK(camera.state() == SensorState::down);
}

TEST_CASE("camera: a camera that vanishes is down, reopened, and its seq goes on", "[camera][driver]") {
  Script script;
  script.present = true;
  testing::FrameLog log;
  ThreadedCamera camera(std::make_unique<ScriptedBackend>(script), log.callbacks(), 100ms, fast_timing());
  camera.start();
  REQUIRE(wait_for([&] { return log.frame_count() >= 5; }, 10s));
  with(script, [&] { script.vanish = true; });
  REQUIRE(wait_for([&] { return camera.state() == SensorState::down; }, 10s));
  // Its first reason; the reopen that follows at once may already have failed with its own.
  CHECK(log.reported_with_reason(SensorState::down, "unplugged"));
  // Absent for a few attempts, then back.
  REQUIRE(wait_for([&] { return camera.counters().open_failures >= 2; }, 10s));
  const auto before = log.frame_count();
  with(script, [&] { script.present = true; });
  REQUIRE(wait_for([&] { return log.frame_count() >= before + 5; }, 10s));
  CHECK(camera.state() == SensorState::ok);
  CHECK(camera.counters().reconnects == 1);
  camera.stop();

  const auto frames = log.frames();
  for (std::size_t i = 1; i < frames.size(); ++i) CHECK(frames[i].seq == frames[i - 1].seq + 1);
}

TEST_CASE("camera: a silent camera is stale, then down and reopened", "[camera][driver]") {
  Script script;
  script.present = true;
  testing::FrameLog log;
  ThreadedCamera camera(std::make_unique<ScriptedBackend>(script), log.callbacks(), 100ms, fast_timing());
  camera.start();
  REQUIRE(wait_for([&] { return log.frame_count() >= 3; }, 10s));
  with(script, [&] { script.streaming = false; });
  REQUIRE(wait_for([&] { return camera.state() == SensorState::stale; }, 10s));
  REQUIRE(wait_for([&] { return camera.state() == SensorState::down; }, 10s));
  CHECK_THAT(log.last_reason(), Catch::Contains("no frame for"));
  REQUIRE(wait_for(  // reopened by itself
      [&] {
        std::lock_guard lock(script.mutex);
        return script.opens >= 2;
      },
      10s));
  with(script, [&] { script.streaming = true; });
  REQUIRE(wait_for([&] { return camera.state() == SensorState::ok; }, 10s));
  camera.stop();

  // The heartbeat saw every step: ok, stale, down, ok.
  std::vector<SensorState> sequence;
  for (const auto& [state, reason] : log.states()) {
    if (sequence.empty() || sequence.back() != state) sequence.push_back(state);
  }
  const std::vector<SensorState> expected{SensorState::down, SensorState::ok, SensorState::stale,
                                          SensorState::down, SensorState::ok, SensorState::down};
  CHECK(sequence == expected);
}

TEST_CASE("camera: frames the device lost leave a gap in seq and are counted", "[camera][driver]") {
  Script script;
  script.present = true;
  testing::FrameLog log;
  ThreadedCamera camera(std::make_unique<ScriptedBackend>(script), log.callbacks(), 100ms, fast_timing());
  camera.start();
  REQUIRE(wait_for([&] { return log.frame_count() >= 3; }, 10s));
  with(script, [&] { script.drop_next = 3; });
  REQUIRE(wait_for([&] { return camera.counters().dropped_frames == 3 && log.frame_count() >= 8; }, 10s));
  camera.stop();
  camera.stop();  // harmless

  int gaps = 0;
  const auto frames = log.frames();
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const auto step = frames[i].seq - frames[i - 1].seq;
    CHECK((step == 1 || step == 4));
    if (step == 4) ++gaps;
  }
  CHECK(gaps == 1);
  CHECK(camera.counters().frames == frames.size());
}
