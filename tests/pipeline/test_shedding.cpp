// Load shedding, live: scans offered at the sensor's 40 Hz from a thread of their own, a pipeline
// whose cycles are made slower than that on purpose. Whatever the policy, no backlog builds up, the
// scans that are processed come in order, and the pipeline says it is shedding.
#include <catch2/catch.hpp>

#include <atomic>
#include <filesystem>
#include <mutex>
#include <thread>

#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/pipeline/pipeline.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

class Collector final : public pipeline::CycleSink {
 public:
  void on_cycle(const pipeline::CycleResult& r) override {
    std::lock_guard lock(mutex_);
    seqs_.push_back(r.scan_seq);
  }
  std::vector<std::uint64_t> seqs() const {
    std::lock_guard lock(mutex_);
    return seqs_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::uint64_t> seqs_;
};

struct Outcome {
  std::vector<std::uint64_t> processed;
  std::size_t processed_after_offers_stopped = 0;
  pipeline::PipelineStats stats;
  bool shedding_seen = false;
};

// 3 s of scans at 40 Hz into a pipeline whose every cycle takes an extra 60 ms.
Outcome run(config::ShedPolicy policy) {
  auto model = laser::load_model(std::string(UGVWATCH_SOURCE_DIR) + "/models/laser-model.txt");
  pipeline::PipelineOptions options;
  options.shed_policy = policy;
  Collector sink;
  pipeline::Pipeline p(options, std::make_unique<laser::LaserDetector>(std::move(model)), nullptr, sink);
  p.set_before_cycle_hook([] { std::this_thread::sleep_for(60ms); });
  p.start();
  sim::SceneSimulator scene(sim::ScenarioKind::gym_static, 5);
  Outcome out;
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < 120; ++k) {
    std::this_thread::sleep_until(start + k * 25ms);
    auto s = scene.scan_at(static_cast<std::int64_t>(k) * 25'000'000).scan;
    s.seq = k;
    s.host_ns = realtime_ns() - 25'000'000;
    s.received_ns = realtime_ns();
    p.offer_scan(s);
    if (p.stats().shedding) out.shedding_seen = true;
  }
  const auto at_stop = sink.seqs().size();
  std::this_thread::sleep_for(500ms);
  out.stats = p.stats();
  p.stop();
  out.processed = sink.seqs();
  out.processed_after_offers_stopped = out.processed.size() - at_stop;
  return out;
}

}  // namespace

TEST_CASE("pipeline: a slow pipeline sheds by the configured rule instead of building a backlog", "[pipeline][shed]") {
  for (const auto policy : {config::ShedPolicy::drop_oldest, config::ShedPolicy::drop_newest}) {
    INFO("policy " << config::to_string(policy));
    const auto out = run(policy);
    // About 1000 / (60 + cycle) cycles a second were possible, a third of the scans: the rest shed.
    REQUIRE(out.processed.size() >= 20);
    CHECK(out.processed.size() <= 70);
    CHECK(out.stats.scans_shed + out.stats.scans_dropped + out.processed.size() == 120);
    CHECK(out.stats.scans_shed > 40);
    CHECK(out.shedding_seen);
    // In order, none twice.
    for (std::size_t i = 1; i < out.processed.size(); ++i) CHECK(out.processed[i] > out.processed[i - 1]);
    // No backlog: when the sensor stops, at most the scan in work and the one waiting remain.
    CHECK(out.processed_after_offers_stopped <= 2);
    if (policy == config::ShedPolicy::drop_oldest) {
      // The newest scan is always the one kept: the last one offered is processed.
      CHECK(out.processed.back() == 119);
    }
  }
}
