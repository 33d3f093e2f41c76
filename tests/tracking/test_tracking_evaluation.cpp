#include <catch2/catch.hpp>
#include <iostream>
#include <string>

#include "ugvwatch/config/config.hpp"
#include "ugvwatch/laser/model_io.hpp"
#include "ugvwatch/tracking/tracking_evaluation.hpp"
#include "ugvwatch/wiring/laser_options.hpp"
#include "ugvwatch/wiring/tracking_options.hpp"

using namespace ugvwatch;
using namespace ugvwatch::tracking;

namespace {

// The simulator's model: these are simulated scenes (docs/evaluation.md, "The shipped model").
laser::Model simulator_model() {
  return laser::load_model(std::string(UGVWATCH_SOURCE_DIR) + "/models/laser-model-sim.txt");
}

TrackingEvaluationSettings default_settings() {
  const config::Config config;
  TrackingEvaluationSettings s;
  s.tracker = wiring::tracker_params(config.tracking);
  s.segmentation = wiring::segmentation_params(config.segmentation);
  s.human_threshold = 0.5;  // the simulator model's operating point
  return s;
}

}  // namespace

TEST_CASE("tracking evaluation: on 20 s of the moving gym the tracker removes nearly every id switch",
          "[tracking][evaluation]") {
  const TrackingScenario scenario{sim::ScenarioKind::gym_moving, 101, 800};
  const TrackingScenarioResult r = evaluate_tracking(scenario, simulator_model(), default_settings());
  INFO("MOTA none " << r.no_tracker.mota() << ", without odometry " << r.tracker_without_odometry.mota()
                    << ", with " << r.tracker_with_odometry.mota());
  // Every variant is scored against the same ground truth.
  REQUIRE(r.no_tracker.ground_truth > 1000);
  CHECK(r.tracker_without_odometry.ground_truth == r.no_tracker.ground_truth);
  CHECK(r.tracker_with_odometry.ground_truth == r.no_tracker.ground_truth);
  CHECK(r.no_tracker.frames == 800);
  // Raw detections change id every scan: nearly every match after a person's first is a switch.
  CHECK(r.no_tracker.id_switches > r.no_tracker.matches / 2);
  for (const ClearMotCounts* c : {&r.tracker_without_odometry, &r.tracker_with_odometry}) {
    // The floor: the laser detector finds about half of the visible people at p >= 0.5 (misses
    // dominate), and the tracker must not lose much of that to its confirmation delay.
    CHECK(c->mota() > 0.30);
    CHECK(c->mota() > r.no_tracker.mota() + 0.25);
    CHECK(c->id_switches * 20 < r.no_tracker.id_switches);
    CHECK(c->false_positives <= r.no_tracker.false_positives);
    CHECK(c->motp_m() < default_settings().match_threshold_m);
  }
}

TEST_CASE(
    "tracking evaluation: the report gets a heading, the rules and one table of three rows per scenario",
    "[tracking][evaluation]") {
  const std::vector<TrackingScenario> scenarios{{sim::ScenarioKind::gym_static, 101, 120},
                                                {sim::ScenarioKind::outdoor_moving, 7, 120}};
  evaluation::Report report;
  std::vector<std::string> progress;
  add_tracking_evaluation(report, scenarios, simulator_model(), default_settings(),
                          [&](std::string_view line) { progress.emplace_back(line); });
  REQUIRE(report.tables().size() == 1);
  const evaluation::Table& table = report.tables()[0];
  CHECK(table.name == "tracking_clear_mot");
  CHECK(table.columns.size() == 11);
  REQUIRE(table.rows.size() == 6);
  CHECK(table.rows[0][0] == "gym_static");
  CHECK(table.rows[3][0] == "outdoor_moving");
  CHECK(table.rows[4][2] == "Kalman, no odometry");
  CHECK(table.rows[5][1] == "120");
  CHECK(progress.size() == 2);
  const std::string markdown = report.markdown();
  CHECK(markdown.find("Tracking (CLEAR-MOT)") != std::string::npos);
  CHECK(markdown.find("Bernardin and Stiefelhagen") != std::string::npos);
  CHECK(default_tracking_scenarios().size() == 3);
}

// Not run by ctest: the default evaluation, printed for docs/tracking.md.
TEST_CASE("tracking evaluation: the default run as Markdown", "[.][tracking][report]") {
  evaluation::Report report;
  const std::vector<TrackingScenario> scenarios = default_tracking_scenarios();
  add_tracking_evaluation(report, scenarios, simulator_model(), default_settings());
  REQUIRE(report.tables().size() == 1);
  CHECK(report.tables()[0].rows.size() == 3 * scenarios.size());
  std::cout << report.markdown();
}
