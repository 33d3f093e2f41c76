// Overlapped cycles on replay (ugvwatch/pipeline/cycle_workers.hpp): with the detection of several
// scans on cycle workers at once, the pipeline gives the cycles it gives one scan after the other,
// in the same order, with the daemon's own vision stage on frames where people are to be seen.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <thread>
#include <vector>

#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/pipeline/pipeline.hpp"
#include "ugvwatch/sim/scene_camera.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"
#include "ugvwatch/vision/svm_model.hpp"
#include "ugvwatch/vision/vision_detector.hpp"
#include "ugvwatch/wiring/vision_options.hpp"
#include "vision_stage.hpp"

using namespace ugvwatch;

namespace {

// Where gym_static's walker crosses in front of the robot, inside the camera's view.
constexpr auto kScene = sim::ScenarioKind::gym_static;
constexpr std::uint64_t kSeed = 4;
constexpr std::int64_t kSceneStartNs = 30'000'000'000;
constexpr std::int64_t kScanPeriodNs = 25'000'000;
constexpr std::int64_t kFramePeriodNs = 33'333'333;
constexpr std::int64_t kEpochNs = 1'000'000'000;
constexpr std::uint64_t kScans = 160;  // 4 s
constexpr std::uint64_t kFrames = 120;

struct Recorded {
  std::vector<Scan> scans;
  std::vector<Frame> frames;
};

// The scans and frames of 4 s of the scene, stamped as a replay offers them.
const Recorded& recorded() {
  static const Recorded r = [] {
    Recorded out;
    const config::CalibrationSettings calibration;
    const auto sprites = sim::load_sample_sprites(std::filesystem::path(UGVWATCH_TEST_CACHE) / "sprites");
    const sim::SceneFrameRenderer renderer(calibration, 752, 480, sprites);
    sim::SceneSimulator scene(kScene, kSeed);
    sim::SceneSimulator seen(kScene, kSeed);  // the camera's view, apart from the laser's
    for (std::uint64_t k = 0; k < kScans; ++k) {
      const auto t = static_cast<std::int64_t>(k) * kScanPeriodNs;
      auto s = scene.scan_at(kSceneStartNs + t).scan;
      s.seq = k;
      s.host_ns = kEpochNs + t;
      s.received_ns = s.host_ns + kScanPeriodNs;
      out.scans.push_back(std::move(s));
    }
    for (std::uint64_t k = 0; k < kFrames; ++k) {
      const auto t = static_cast<std::int64_t>(k) * kFramePeriodNs;
      Frame f;
      renderer.render(seen.scan_at(kSceneStartNs + t), k, f);
      f.seq = k;
      f.host_ns = kEpochNs + t;
      f.received_ns = f.host_ns + 5'000'000;
      out.frames.push_back(std::move(f));
    }
    return out;
  }();
  return r;
}

struct Cycle {
  std::uint64_t scan_seq = 0;
  bool had_frame = false;
  bool alarm = false;
  std::vector<pipeline::ClusterResult> clusters;
  std::vector<pipeline::CameraRegion> regions;
};

bool same_cluster(const pipeline::ClusterResult& a, const pipeline::ClusterResult& b) {
  return a.index == b.index && a.x == b.x && a.y == b.y && a.p_laser == b.p_laser && a.p_camera == b.p_camera &&
         a.p == b.p && a.human == b.human && a.in_zone == b.in_zone;
}
bool same_region(const pipeline::CameraRegion& a, const pipeline::CameraRegion& b) {
  return a.classified == b.classified && a.x == b.x && a.y == b.y && a.width == b.width && a.height == b.height &&
         a.positive == b.positive && a.windows == b.windows && a.positive_windows == b.positive_windows;
}
bool operator==(const Cycle& a, const Cycle& b) {
  return a.scan_seq == b.scan_seq && a.had_frame == b.had_frame && a.alarm == b.alarm &&
         std::equal(a.clusters.begin(), a.clusters.end(), b.clusters.begin(), b.clusters.end(), same_cluster) &&
         std::equal(a.regions.begin(), a.regions.end(), b.regions.begin(), b.regions.end(), same_region);
}

struct Run {
  std::vector<Cycle> cycles;
  pipeline::PipelineStats stats;
};

// The recording replayed through a pipeline with `replay_workers` cycle workers (0: one by one),
// the laser and the camera offered from threads of their own, as the daemon's readers do.
Run replay(std::size_t replay_workers) {
  struct Collector final : pipeline::CycleSink {
    std::vector<Cycle> cycles;
    bool inputs_shown = true;  // checked after the run: Catch's macros are for the test's thread
    void on_cycle(const pipeline::CycleResult& r) override {
      cycles.push_back({r.scan_seq, r.had_frame, r.alarm, r.clusters, {r.regions.begin(), r.regions.end()}});
      // What a viewer is shown points at the cycle's own inputs.
      if (r.scan == nullptr || r.scan->seq != r.scan_seq || (r.frame != nullptr) != r.had_frame) inputs_shown = false;
    }
  } sink;
  const auto& rec = recorded();
  pipeline::PipelineOptions options;
  options.timing = pipeline::Timing::replay;
  options.sync.tolerance_ns = kFramePeriodNs / 2;
  options.fusion_rule = fusion::FusionRule::mean;
  options.replay_workers = replay_workers;
  const config::CalibrationSettings calibration;
  auto detector = std::make_unique<vision::VisionDetector>(vision::CameraModel(calibration, {752, 480}),
                                                           vision::default_people_model(), wiring::vision_options({}));
  pipeline::Pipeline p(
      options,
      std::make_unique<laser::LaserDetector>(laser::load_model(std::string(UGVWATCH_SOURCE_DIR) + "/models/laser-model-sim.txt")),
      std::make_unique<daemon::VisionStage>(std::move(detector), calibration, 1), sink);
  p.set_camera_live(true);
  p.start();
  std::thread camera([&] {
    for (const auto& f : rec.frames) p.offer_frame(f);
    p.set_camera_live(false);
  });
  for (const auto& s : rec.scans) p.offer_scan(s);
  p.end_of_input();
  camera.join();
  p.wait_until_idle();
  p.stop();
  CHECK(sink.inputs_shown);
  return {std::move(sink.cycles), p.stats()};
}

}  // namespace

TEST_CASE("replay overlap: cycles on workers are the cycles run one by one, in scan order", "[daemon][replay][overlap]") {
  // As in ugvwatchd: OpenCV's own pool off, the stage's threads the only parallelism.
  const int opencv_threads = cv::getNumThreads();
  cv::setNumThreads(0);
  const auto serial = replay(0);
  const auto overlapped = replay(2);
  const auto again = replay(2);
  cv::setNumThreads(opencv_threads);

  CHECK(serial.stats.overlapped == 0);
  CHECK(overlapped.stats.overlapped == kScans);
  CHECK(overlapped.stats.cycles == kScans);
  CHECK(overlapped.stats.paired == serial.stats.paired);
  REQUIRE(serial.cycles.size() == kScans);
  REQUIRE(overlapped.cycles.size() == kScans);
  REQUIRE(again.cycles.size() == kScans);
  // The camera had its say: frames paired, people in view classified, some of them positive.
  std::size_t with_frame = 0, judged = 0, positive = 0;
  for (std::size_t i = 0; i < kScans; ++i) {
    INFO("cycle " << i);
    CHECK(serial.cycles[i].scan_seq == i);
    CHECK(overlapped.cycles[i] == serial.cycles[i]);
    CHECK(again.cycles[i] == serial.cycles[i]);
    if (serial.cycles[i].had_frame) ++with_frame;
    for (const auto& c : serial.cycles[i].clusters) {
      if (!c.p_camera) continue;
      ++judged;
      if (*c.p_camera >= 0.5) ++positive;
    }
  }
  INFO(with_frame << " cycles with a frame, " << judged << " clusters judged by the camera, " << positive
                  << " positive");
  CHECK(with_frame > kScans / 2);
  CHECK(judged > 50);
  CHECK(positive > 0);
}
