// The pipeline thread's boundary (docs/reliability.md): a camera stage or a sink that throws costs
// the camera half of that cycle, or that cycle, never the pipeline thread (before, the exception
// reached std::terminate and took the process, laser alarms and all).
#include <catch2/catch.hpp>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "cycle_collector.hpp"
#include "scene_scans.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/pipeline/pipeline.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"

using namespace ugvwatch;

namespace {

// Gives every cluster P_camera 0.9, and throws on the cycles of every third scan.
class FailingCameraStage final : public pipeline::CameraStage {
 public:
  void classify(const Frame& frame, std::span<const laser::LaserDetection>,
                std::span<std::optional<double>> p_camera) override {
    for (auto& p : p_camera) p = 0.9;  // written before the throw: the pipeline must discard it
    if (frame.seq % 3 == 0) throw std::runtime_error("frame " + std::to_string(frame.seq) + " is bad");
  }
};

// Keeps every cycle; throws on the cycle of scan 7.
}  // namespace

TEST_CASE("pipeline: a camera stage or a sink that throws costs that cycle's vision or that cycle but not the thread",
          "[pipeline][fault]") {
  auto model = laser::load_model(std::string(UGVWATCH_SOURCE_DIR) + "/models/laser-model-sim.txt");
  pipeline::PipelineOptions options;
  options.timing = pipeline::Timing::replay;
  testing::CycleCollector sink(7);
  pipeline::Pipeline p(options, std::make_unique<laser::LaserDetector>(std::move(model)),
                       std::make_unique<FailingCameraStage>(), sink);
  p.start();
  p.set_camera_live(true);
  sim::SceneSimulator scene(sim::ScenarioKind::gym_static, 5);
  constexpr std::uint64_t kScans = 40;
  constexpr std::int64_t kPeriod = 25'000'000;
  // Frames and scans from threads of their own, as a replay offers them: on replay each offer
  // waits for room, and the pipeline needs the other stream to go on.
  std::thread frames([&] {
    Frame frame;
    frame.width = 752;
    frame.height = 480;
    frame.stride = 752;
    frame.pixels.assign(752u * 480u, 128);
    for (std::uint64_t k = 0; k < kScans; ++k) {
      const auto t = 1'000'000'000 + static_cast<std::int64_t>(k) * kPeriod;
      frame.seq = k;
      frame.host_ns = t;
      frame.received_ns = t + 1'000'000;
      p.offer_frame(frame);
    }
    p.set_camera_live(false);
  });
  for (std::uint64_t k = 0; k < kScans; ++k) p.offer_scan(testing::scene_scan(scene, k));
  frames.join();
  p.end_of_input();
  p.wait_until_idle();
  const auto stats = p.stats();
  p.stop();

  // Every scan but the one whose sink threw came out, in order; the thread went on to the end.
  const auto cycles = sink.cycles();
  CHECK(stats.cycle_errors == 1);
  CHECK(stats.cycles == kScans - 1);
  REQUIRE(cycles.size() == kScans - 1);
  std::size_t failed_vision = 0, with_camera = 0;
  for (const auto& c : cycles) {
    CHECK(c.scan_seq != 7);
    REQUIRE(c.had_frame);
    for (const auto& cluster : c.clusters) {
      // A cycle whose camera stage threw is laser-only: none of what it wrote before is kept.
      if (c.scan_seq % 3 == 0) {
        CHECK_FALSE(cluster.p_camera.has_value());
        CHECK(cluster.p == cluster.p_laser);
      } else {
        CHECK(cluster.p_camera == 0.9);
      }
    }
    if (c.scan_seq % 3 == 0) ++failed_vision;
    if (c.scan_seq % 3 != 0 && !c.clusters.empty()) ++with_camera;
  }
  CHECK(stats.vision_errors == failed_vision);  // scan 7's vision ran (7 % 3 != 0); its sink threw
  CHECK(failed_vision == 14);
  CHECK(with_camera > 10);
  CHECK(p.last_vision_error() == "frame 39 is bad");
}
