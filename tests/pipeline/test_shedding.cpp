// Load shedding, live: scans offered at the sensor's 40 Hz from a thread of their own, a pipeline
// whose cycles are made slower than that on purpose. Whatever the policy, no backlog builds up, the
// scans that are processed come in order, and the pipeline says it is shedding. Then each policy
// by what it alone does, on a backlog of known scans held up behind one cycle.
#include <atomic>
#include <catch2/catch.hpp>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>

#include "cycle_collector.hpp"
#include "ugvwatch/common/clock.hpp"
#include "ugvwatch/config/config.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/pipeline/pipeline.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"

using namespace ugvwatch;
using namespace std::chrono_literals;

namespace {

struct Outcome {
  std::vector<std::uint64_t> processed;
  std::size_t processed_after_offers_stopped = 0;
  pipeline::PipelineStats stats;
  bool shedding_seen = false;
};

// 3 s of scans at 40 Hz into a pipeline whose every cycle takes an extra 60 ms.
Outcome run(pipeline::ShedPolicy policy) {
  auto model = laser::load_model(std::string(UGVWATCH_SOURCE_DIR) + "/models/laser-model-sim.txt");
  pipeline::PipelineOptions options;
  options.shed_policy = policy;
  testing::CycleCollector sink;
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
  for (const auto policy : {pipeline::ShedPolicy::drop_oldest, pipeline::ShedPolicy::drop_newest}) {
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
    if (policy == pipeline::ShedPolicy::drop_oldest) {
      // The newest scan is always the one kept: the last one offered is processed.
      CHECK(out.processed.back() == 119);
    }
  }
}

namespace {

struct CycleSeen {
  std::uint64_t seq = 0;
  bool had_frame = false;
  bool vision_skipped = false;
  bool camera_ran = false;  // a cluster of the cycle has a P_camera
  std::size_t clusters = 0;
};

class CycleRecorder final : public pipeline::CycleSink {
 public:
  void on_cycle(const pipeline::CycleResult& r) override {
    CycleSeen seen{r.scan_seq, r.had_frame, r.vision_skipped, false, r.clusters.size()};
    for (const auto& c : r.clusters) seen.camera_ran = seen.camera_ran || c.p_camera.has_value();
    std::lock_guard lock(mutex_);
    cycles_.push_back(seen);
  }
  std::vector<CycleSeen> cycles() const {
    std::lock_guard lock(mutex_);
    return cycles_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<CycleSeen> cycles_;
};

// A camera stage that sees every cluster it is asked about: a P_camera in a cycle's result says
// that the camera stage ran for it, none that it was skipped.
class CameraSeesAll final : public pipeline::CameraStage {
 public:
  void classify(const Frame&, std::span<const laser::LaserDetection>,
                std::span<std::optional<double>> p_camera) override {
    for (auto& p : p_camera) p = 0.75;
  }
};

// Holds the pipeline's first cycle until released, so that a backlog of known scans builds up
// behind it: the shed policy then decides on exactly that backlog, whatever the machine's speed.
class FirstCycleGate {
 public:
  void before_cycle() {
    std::unique_lock lock(mutex_);
    if (!first_) return;
    first_ = false;
    entered_ = true;
    cv_.notify_all();
    cv_.wait(lock, [&] { return open_; });
  }
  void wait_entered() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return entered_; });
  }
  void release() {
    std::lock_guard lock(mutex_);
    open_ = true;
    cv_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool first_ = true;
  bool entered_ = false;
  bool open_ = false;
};

struct BacklogOutcome {
  std::vector<CycleSeen> cycles;
  pipeline::PipelineStats stats;
};

// Scan 0 (with its frame) goes into a cycle that is held; scans 1..5 (each with its frame) queue
// up behind it; then the cycle finishes and the policy meets a backlog of five.
BacklogOutcome run_with_backlog(pipeline::ShedPolicy policy) {
  auto model = laser::load_model(std::string(UGVWATCH_SOURCE_DIR) + "/models/laser-model-sim.txt");
  pipeline::PipelineOptions options;
  options.shed_policy = policy;
  CycleRecorder sink;
  FirstCycleGate gate;
  pipeline::Pipeline p(options, std::make_unique<laser::LaserDetector>(std::move(model)),
                       std::make_unique<CameraSeesAll>(), sink);
  p.set_before_cycle_hook([&] { gate.before_cycle(); });
  p.set_camera_live(true);
  p.start();
  sim::SceneSimulator scene(sim::ScenarioKind::gym_static, 5);
  const auto base_ns = realtime_ns();
  const auto offer = [&](std::uint64_t k) {
    const auto stamp = base_ns + static_cast<std::int64_t>(k) * 25'000'000;
    Frame frame;  // exposed at the scan's stamp: its partner, settled as soon as it is there
    frame.seq = k;
    frame.host_ns = stamp;
    frame.received_ns = realtime_ns();
    frame.width = frame.height = frame.stride = 4;
    frame.pixels.assign(16, 0);
    p.offer_frame(frame);
    auto s = scene.scan_at(static_cast<std::int64_t>(k) * 25'000'000).scan;
    s.seq = k;
    s.host_ns = stamp;
    s.received_ns = realtime_ns();
    p.offer_scan(s);
  };
  offer(0);
  gate.wait_entered();
  for (std::uint64_t k = 1; k <= 5; ++k) offer(k);
  gate.release();
  p.wait_until_idle();
  BacklogOutcome out;
  out.stats = p.stats();
  p.stop();
  out.cycles = sink.cycles();
  return out;
}

std::vector<std::uint64_t> seqs_of(const std::vector<CycleSeen>& cycles) {
  std::vector<std::uint64_t> seqs;
  for (const auto& c : cycles) seqs.push_back(c.seq);
  return seqs;
}

}  // namespace

TEST_CASE("pipeline: drop_oldest skips the queued scans and processes the newest", "[pipeline][shed]") {
  const auto out = run_with_backlog(pipeline::ShedPolicy::drop_oldest);
  CHECK(seqs_of(out.cycles) == std::vector<std::uint64_t>{0, 5});
  CHECK(out.stats.scans_shed == 4);  // 1..4, the oldest of the backlog
  CHECK(out.stats.vision_shed == 0);
  for (const auto& c : out.cycles) {
    CHECK(c.had_frame);
    CHECK_FALSE(c.vision_skipped);
    CHECK(c.camera_ran == (c.clusters > 0));
  }
}

TEST_CASE("pipeline: drop_newest processes the oldest queued scan and skips those that arrived after it",
          "[pipeline][shed]") {
  const auto out = run_with_backlog(pipeline::ShedPolicy::drop_newest);
  CHECK(seqs_of(out.cycles) == std::vector<std::uint64_t>{0, 1});
  CHECK(out.stats.scans_shed == 4);  // 2..5, the newest of the backlog
  CHECK(out.stats.vision_shed == 0);
  for (const auto& c : out.cycles) {
    CHECK(c.had_frame);
    CHECK_FALSE(c.vision_skipped);
    CHECK(c.camera_ran == (c.clusters > 0));
  }
}

TEST_CASE("pipeline: laser_only keeps every scan and skips the camera for the queued ones", "[pipeline][shed]") {
  const auto out = run_with_backlog(pipeline::ShedPolicy::laser_only);
  REQUIRE(seqs_of(out.cycles) == std::vector<std::uint64_t>{0, 1, 2, 3, 4, 5});
  CHECK(out.stats.scans_shed == 0);
  CHECK(out.stats.vision_shed == 4);
  for (const auto& c : out.cycles) {
    INFO("scan " << c.seq);
    REQUIRE(c.clusters > 0);  // so that a P_camera could show
    CHECK(c.had_frame);
    // Scans 1..4 were the backlog behind scan 0: laser only. Scan 5 is the one left when the
    // backlog is gone: the camera again.
    const bool backlog = c.seq >= 1 && c.seq <= 4;
    CHECK(c.vision_skipped == backlog);
    CHECK(c.camera_ran == !backlog);
  }
}
