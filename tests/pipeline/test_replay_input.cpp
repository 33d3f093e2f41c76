// A replay's input: its readers begin while the daemon is still making the pipeline, so a scan
// offered before start() must wait for room like any other on replay, not be dropped (a drop
// changed the replay's datagrams: the cycle missing, the heartbeats counting it).
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>

#include "scene_scans.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/pipeline/pipeline.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"

using namespace ugvwatch;

TEST_CASE("pipeline: on replay, scans offered before start() wait for room instead of being dropped",
          "[pipeline][replay]") {
  struct Counter final : pipeline::CycleSink {
    std::atomic<std::uint64_t> cycles{0};
    void on_cycle(const pipeline::CycleResult&) override { ++cycles; }
  } sink;
  pipeline::PipelineOptions options;
  options.timing = pipeline::Timing::replay;
  options.scan_queue = 4;  // far fewer than the reader offers before the pipeline runs
  options.replay_workers = GENERATE(0u, 2u);
  INFO("replay workers: " << options.replay_workers);
  pipeline::Pipeline p(options,
                       std::make_unique<laser::LaserDetector>(
                           laser::load_model(std::string(UGVWATCH_SOURCE_DIR) + "/models/laser-model-sim.txt")),
                       nullptr, sink);
  constexpr std::uint64_t kScans = 20;
  std::atomic<std::uint64_t> offered{0};
  std::thread reader([&] {
    sim::SceneSimulator scene(sim::ScenarioKind::gym_static, 3);
    for (std::uint64_t k = 0; k < kScans; ++k) {
      if (p.offer_scan(test::scene_scan(scene, k))) ++offered;
    }
    p.end_of_input();
  });
  // The reader fills the queue and waits; only then does the pipeline start.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (p.stats().scans_in < options.scan_queue + 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  p.start();
  reader.join();
  p.wait_until_idle();
  p.stop();
  CHECK(offered == kScans);
  CHECK(p.stats().scans_dropped == 0);
  CHECK(sink.cycles == kScans);
}
