// A reload's update reaches the pipeline between two cycles, all of it at once, and no cycle is
// lost for it (docs/configuration.md, "Reload").
#include <catch2/catch.hpp>
#include <mutex>
#include <thread>

#include "cycle_collector.hpp"
#include "replayed_cycles.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/pipeline/pipeline.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"

using namespace ugvwatch;

namespace {

std::unique_ptr<laser::LaserDetector> simulator_detector() {
  return std::make_unique<laser::LaserDetector>(
      laser::load_model(std::string(UGVWATCH_SOURCE_DIR) + "/models/laser-model-sim.txt"));
}

}  // namespace

TEST_CASE("pipeline: an update given while scans flow applies between two cycles, whole", "[pipeline][reload]") {
  pipeline::PipelineOptions options;
  options.timing = pipeline::Timing::replay;
  options.threshold = 0.5;
  options.laser_threshold = 0.5;
  testing::CycleCollector sink;
  pipeline::Pipeline p(options, simulator_detector(), nullptr, sink);
  p.start();
  sim::SceneSimulator scene(sim::ScenarioKind::gym_static, 5);
  constexpr std::uint64_t kScans = 120;
  std::size_t applied_at = 0;
  for (std::uint64_t k = 0; k < kScans; ++k) {
    p.offer_scan(testing::scene_scan(scene, k));
    if (k == kScans / 2) {
      // Given once cycles are under way, so that there is a before and an after.
      for (int i = 0; i < 5000 && sink.count() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      // Nothing can be a human at a threshold above 1; a new detector of the same model beside it.
      pipeline::StageUpdate update;
      update.decision = pipeline::DecisionSettings{fusion::FusionRule::max, 1.01, 1.01, {}, {}, {}};
      update.laser = simulator_detector();
      update.also = [&] { applied_at = sink.count(); };
      p.update_between_cycles(std::move(update));
    }
  }
  p.end_of_input();
  p.wait_until_idle();
  p.stop();
  CHECK_FALSE(p.update_pending());
  p.release_replaced();

  const auto cycles = sink.cycles();
  REQUIRE(cycles.size() == kScans);
  REQUIRE(applied_at > 0);
  REQUIRE(applied_at < kScans);
  std::size_t humans_before = 0;
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    CHECK(cycles[i].scan_seq == i);
    for (const auto& c : cycles[i].clusters) {
      if (i < applied_at) {
        humans_before += c.human ? 1 : 0;
        CHECK(c.human == (c.p_laser >= 0.5));
      } else {
        CHECK_FALSE(c.human);
      }
    }
  }
  CHECK(humans_before > 0);
}

TEST_CASE("pipeline: two updates given before the thread takes them merge, the later one winning",
          "[pipeline][reload]") {
  pipeline::PipelineOptions options;
  options.timing = pipeline::Timing::replay;
  testing::CycleCollector sink;
  pipeline::Pipeline p(options, simulator_detector(), nullptr, sink);
  // Not started: both wait, then the thread's first pass applies them together.
  std::vector<int> order;
  pipeline::StageUpdate first;
  first.decision = pipeline::DecisionSettings{fusion::FusionRule::max, 1.01, 1.01, {}, {}, {}};
  first.also = [&] { order.push_back(1); };
  p.update_between_cycles(std::move(first));
  pipeline::StageUpdate second;
  second.decision = pipeline::DecisionSettings{fusion::FusionRule::max, 0.0, 0.0, {}, {}, {}};
  second.also = [&] { order.push_back(2); };
  p.update_between_cycles(std::move(second));
  CHECK(p.update_pending());
  p.start();
  sim::SceneSimulator scene(sim::ScenarioKind::gym_static, 5);
  p.offer_scan(testing::scene_scan(scene, 0));
  p.end_of_input();
  p.wait_until_idle();
  p.stop();
  CHECK(order == std::vector<int>{1, 2});
  const auto cycles = sink.cycles();
  REQUIRE(cycles.size() == 1);
  REQUIRE_FALSE(cycles[0].clusters.empty());
  for (const auto& c : cycles[0].clusters) CHECK(c.human);  // threshold 0: the second update's
}

TEST_CASE("pipeline: the alarm is a human inside the zone, its edges included", "[pipeline][alarm]") {
  // The zone by itself: closed on every side.
  const pipeline::AlarmZone zone{0.0, 10.0, -5.0, 5.0};
  CHECK(zone.contains(10.0, -5.0));
  CHECK(zone.contains(0.0, 5.0));
  CHECK_FALSE(zone.contains(10.001, 0.0));
  CHECK_FALSE(zone.contains(5.0, -5.001));

  // In the pipeline: a cycle raises the alarm exactly when one of its humans is in the zone.
  pipeline::PipelineOptions options;
  // The scene's person stands about (5.5, 8): the zone's edge at y = 8 cuts through the places its
  // cluster is seen at, scan by scan.
  options.zone = pipeline::AlarmZone{0.0, 30.0, 0.0, 8.0};
  const auto cycles = testing::replayed_cycles(options, sim::ScenarioKind::gym_static, 5, 40);
  std::size_t alarms = 0, humans_outside = 0;
  for (const auto& cycle : cycles) {
    bool expected = false;
    for (const auto& c : cycle.clusters) {
      CHECK(c.in_zone == options.zone.contains(c.x, c.y));
      expected = expected || (c.human && c.in_zone);
      if (c.human && !c.in_zone) ++humans_outside;
    }
    CHECK(cycle.alarm == expected);
    alarms += cycle.alarm ? 1 : 0;
  }
  CHECK(alarms > 0);
  CHECK(humans_outside > 0);  // humans outside the zone raise nothing
}
