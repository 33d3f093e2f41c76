// The tracker on the scene simulator's scenarios, scored with CLEAR-MOT against the simulator's
// ground truth: laser detector -> humans (p >= threshold) -> tracker, with and without the robot's
// odometry, beside raw detections given a new id every scan ("no tracker").
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "ugvwatch/evaluation/progress.hpp"
#include "ugvwatch/evaluation/report.hpp"
#include "ugvwatch/evaluation/table.hpp"
#include "ugvwatch/laser/model.hpp"
#include "ugvwatch/laser/segmentation.hpp"
#include "ugvwatch/sim/scenarios.hpp"
#include "ugvwatch/tracking/clear_mot.hpp"
#include "ugvwatch/tracking/tracker_params.hpp"

namespace ugvwatch::tracking {

struct TrackingScenario {
  sim::ScenarioKind kind = sim::ScenarioKind::gym_moving;
  std::uint64_t seed = 101;
  std::size_t scans = 2000;  // consecutive scans at 40 Hz from time 0
};

struct TrackingEvaluationSettings {
  TrackerParams tracker;
  laser::SegmentationParams segmentation;
  double human_threshold = 0.5;    // P_laser at or above: a detected human, passed to the tracker
  double match_threshold_m = 0.5;  // CLEAR-MOT distance threshold
  // A person is ground truth in a scan when at least this many beams of it hit them (the
  // segmentation drops smaller clusters, so fewer cannot be detected at all).
  std::size_t min_visible_beams = 3;
};

struct TrackingScenarioResult {
  TrackingScenario scenario;
  ClearMotCounts no_tracker;                // each detection its own one-scan track
  ClearMotCounts tracker_without_odometry;  // detections of confirmed tracks, with the track id
  ClearMotCounts tracker_with_odometry;
};

// Seed 101: gym_static for 2000 scans (50 s), gym_moving and outdoor_moving for 8000 (200 s, so
// that the robot turns). About 11 s of one core in a RelWithDebInfo build.
[[nodiscard]] std::vector<TrackingScenario> default_tracking_scenarios();

// Throws what the tracker, the detector or the simulator throw (none for valid settings).
[[nodiscard]] TrackingScenarioResult evaluate_tracking(const TrackingScenario& scenario,
                                                       const laser::Model& model,
                                                       const TrackingEvaluationSettings& settings);

// Columns: scenario, tracker, MOTA, MOTP, id switches, fragmentations, false positives, misses,
// matches, ground truth; three rows per scenario.
[[nodiscard]] evaluation::Table tracking_table(std::span<const TrackingScenarioResult> results,
                                               const TrackingEvaluationSettings& settings);

// Evaluates every scenario and appends a heading (at `heading_level`), a paragraph stating the
// rules, and the table (named "tracking_clear_mot").
void add_tracking_evaluation(evaluation::Report& report, std::span<const TrackingScenario> scenarios,
                             const laser::Model& model, const TrackingEvaluationSettings& settings,
                             const evaluation::ProgressFn& progress = {}, int heading_level = 2);

}  // namespace ugvwatch::tracking
