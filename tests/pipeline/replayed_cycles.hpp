// Every cycle of a replayed stretch of a simulated scene, judged by the simulator-only model:
// the pipeline run as a replay runs it, for tests of what the cycles decide.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "scene_scans.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/pipeline/pipeline.hpp"

namespace ugvwatch::testing {

inline std::vector<pipeline::CycleResult> replayed_cycles(pipeline::PipelineOptions options,
                                                          sim::ScenarioKind scene_kind, std::uint64_t seed,
                                                          std::uint64_t scans) {
  struct Collector final : pipeline::CycleSink {
    std::vector<pipeline::CycleResult> cycles;
    void on_cycle(const pipeline::CycleResult& r) override { cycles.push_back(r); }
  } sink;
  options.timing = pipeline::Timing::replay;
  pipeline::Pipeline p(options,
                       std::make_unique<laser::LaserDetector>(laser::load_model(
                           std::string(UGVWATCH_SOURCE_DIR) + "/models/laser-model-sim.txt")),
                       nullptr, sink);
  p.start();
  sim::SceneSimulator scene(scene_kind, seed);
  for (std::uint64_t k = 0; k < scans; ++k) p.offer_scan(scene_scan(scene, k));
  p.end_of_input();
  p.wait_until_idle();
  p.stop();
  return sink.cycles;
}

}  // namespace ugvwatch::testing
