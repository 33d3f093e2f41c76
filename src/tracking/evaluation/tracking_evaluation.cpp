#include "ugvwatch/tracking/tracking_evaluation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <string>

#include "ugvwatch/laser/laser_detector.hpp"
#include "ugvwatch/sim/scene_simulator.hpp"
#include "ugvwatch/tracking/tracker.hpp"

namespace ugvwatch::tracking {

namespace {

Pose2 laser_pose(const sim::SimulatedScan& scan) {
  const sim::RobotPose& pose = scan.robot.pose;
  return {pose.position.x, pose.position.y, pose.yaw_rad};
}

// What a client of the datagrams sees as tracked: the detections of confirmed tracks, at the
// detection's position, under the track's id.
void tracked_hypotheses(std::span<const Detection> detections, const TrackerOutput& output,
                        std::vector<LabelledPosition>& out) {
  out.clear();
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const DetectionTrack& label = output.detections[i];
    if (label.tracked()) out.push_back({label.track_id, detections[i].x_m, detections[i].y_m});
  }
}

std::string fixed(double value, int decimals) {
  if (std::isnan(value)) return "n/a";
  return fmt::format("{:.{}f}", value, decimals);
}

}  // namespace

std::vector<TrackingScenario> default_tracking_scenarios() {
  // The moving robots drive straight for the first 70 to 80 s; 200 s include their turns, where
  // odometry matters.
  return {{sim::ScenarioKind::gym_static, 101, 2000},
          {sim::ScenarioKind::gym_moving, 101, 8000},
          {sim::ScenarioKind::outdoor_moving, 101, 8000}};
}

TrackingScenarioResult evaluate_tracking(const TrackingScenario& scenario, const laser::Model& model,
                                         const TrackingEvaluationSettings& settings) {
  sim::SceneSimulator simulator(scenario.kind, scenario.seed);
  laser::LaserDetector detector(model, settings.segmentation);
  Tracker without_odometry(settings.tracker);
  Tracker with_odometry(settings.tracker);
  ClearMot raw_score(settings.match_threshold_m);
  ClearMot without_odometry_score(settings.match_threshold_m);
  ClearMot with_odometry_score(settings.match_threshold_m);

  std::vector<laser::LaserDetection> clusters;
  std::vector<Detection> humans;
  std::vector<LabelledPosition> truth;
  std::vector<LabelledPosition> hypotheses;
  std::optional<Pose2> previous_pose;
  std::uint64_t next_raw_id = 1;
  for (std::size_t i = 0; i < scenario.scans; ++i) {
    const sim::SimulatedScan scan = simulator.next_scan();
    detector.detect(scan.scan, clusters);
    humans.clear();
    for (const laser::LaserDetection& c : clusters) {
      if (c.probability >= settings.human_threshold) {
        humans.push_back({c.cluster.centroid.x, c.cluster.centroid.y, c.probability});
      }
    }
    truth.clear();
    for (const sim::PersonTruth& person : scan.people) {
      if (person.beam_count < settings.min_visible_beams) continue;
      truth.push_back(
          {static_cast<std::uint64_t>(person.id), person.position_laser.x, person.position_laser.y});
    }

    hypotheses.clear();
    for (const Detection& h : humans) hypotheses.push_back({next_raw_id++, h.x_m, h.y_m});
    raw_score.add_frame(truth, hypotheses);

    tracked_hypotheses(humans, without_odometry.update(scan.scan.host_ns, humans), hypotheses);
    without_odometry_score.add_frame(truth, hypotheses);

    const Pose2 pose = laser_pose(scan);
    std::optional<Odometry> motion;
    if (previous_pose) motion = relative_motion(*previous_pose, pose);
    previous_pose = pose;
    tracked_hypotheses(humans, with_odometry.update(scan.scan.host_ns, humans, motion), hypotheses);
    with_odometry_score.add_frame(truth, hypotheses);
  }
  return {scenario, raw_score.counts(), without_odometry_score.counts(), with_odometry_score.counts()};
}

evaluation::Table tracking_table(std::span<const TrackingScenarioResult> results,
                                 const TrackingEvaluationSettings& settings) {
  evaluation::Table table;
  table.name = "tracking_clear_mot";
  table.title = "Tracking: CLEAR-MOT on the simulated scenarios";
  table.columns = {"scenario",       "scans",           "tracker", "MOTA",    "MOTP (m)",    "id switches",
                   "fragmentations", "false positives", "misses",  "matches", "ground truth"};
  for (const TrackingScenarioResult& r : results) {
    const auto row = [&](const char* name, const ClearMotCounts& c) {
      table.rows.push_back({std::string(sim::to_string(r.scenario.kind)), std::to_string(r.scenario.scans),
                            name, evaluation::percent(c.mota(), 1), fixed(c.motp_m(), 3),
                            std::to_string(c.id_switches), std::to_string(c.fragmentations),
                            std::to_string(c.false_positives), std::to_string(c.misses),
                            std::to_string(c.matches), std::to_string(c.ground_truth)});
    };
    row("none (raw detections)", r.no_tracker);
    row("Kalman, no odometry", r.tracker_without_odometry);
    row("Kalman + odometry", r.tracker_with_odometry);
  }
  table.note = fmt::format(
      "Match threshold {} m; a person counts as ground truth with >= {} beams on them; humans are "
      "clusters with P_laser >= {}. Tracker: gate {} m and chi-square {:.1f}%, confirm after {} hits "
      "in a row, delete after {} misses, process noise {} m/s^2, measurement noise {} m.",
      settings.match_threshold_m, settings.min_visible_beams, settings.human_threshold,
      settings.tracker.gate_distance_m, 100.0 * settings.tracker.gate_probability,
      settings.tracker.confirm_hits, settings.tracker.delete_misses, settings.tracker.process_noise_mps2,
      settings.tracker.measurement_noise_m);
  return table;
}

void add_tracking_evaluation(evaluation::Report& report, std::span<const TrackingScenario> scenarios,
                             const laser::Model& model, const TrackingEvaluationSettings& settings,
                             const evaluation::ProgressFn& progress, int heading_level) {
  std::vector<TrackingScenarioResult> results;
  for (const TrackingScenario& scenario : scenarios) {
    if (progress) {
      progress(fmt::format("tracking: {} seed {}, {} scans", sim::to_string(scenario.kind), scenario.seed,
                           scenario.scans));
    }
    results.push_back(evaluate_tracking(scenario, model, settings));
  }
  report.heading(heading_level, "Tracking (CLEAR-MOT)");
  report.paragraph(fmt::format(
      "The laser detector's humans (P_laser >= {}) of each simulated scan go to the tracker, once without "
      "and once with the robot's odometry (the difference of the simulator's consecutive robot poses). "
      "Hypotheses are the detections of confirmed tracks under their track id, as the alarm datagrams "
      "carry them; \"none\" gives every detection a new id in every scan, so its id switches count what "
      "tracking removes. Ground truth: every person with at least {} beams on them, at their true position "
      "in the laser frame. Per scan, objects keep their last hypothesis while it lies within {} m; the "
      "rest are matched by least total distance (Hungarian) within {} m (Bernardin and Stiefelhagen "
      "2008). MOTA = 1 - (misses + false positives + id switches) / ground truth; MOTP = mean distance "
      "of the matches.",
      settings.human_threshold, settings.min_visible_beams, settings.match_threshold_m,
      settings.match_threshold_m));
  report.table(tracking_table(results, settings));
}

}  // namespace ugvwatch::tracking
