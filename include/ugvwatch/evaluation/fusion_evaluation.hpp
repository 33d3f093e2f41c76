// The fusion part of the paper's evaluation (Fotiadis et al. 2013, section 8.2, Tables 4, 7 and 8):
// per projection method, the laser alone, the camera alone and the three fusion rules, counted on
// the clusters that method's camera saw, with the paper's figures beside ours.
//
// Counting rules. Tables 7 and 8 count exactly the clusters for which the method produced a
// P_camera (visibility "seen"): there every column has an opinion of both sensors. Laser: P_laser;
// camera: P_camera; maximum, mean, Bayes: fusion::fuse(rule, P_laser, P_camera). A cluster is
// called human when its probability is at or above the threshold (0.5 as in the paper). A cluster
// the camera did not see keeps P_laser under every rule (as in the daemon); it is left out of
// Tables 7 and 8 and counted in the whole-scan table only.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ugvwatch/config/config.hpp"
#include "ugvwatch/evaluation/fusion_dataset.hpp"
#include "ugvwatch/evaluation/metrics.hpp"
#include "ugvwatch/evaluation/table.hpp"
#include "ugvwatch/sim/scenarios.hpp"

namespace ugvwatch::evaluation {

// The columns of Tables 7 and 8, in the paper's order.
enum class FusionDetector { laser, camera, maximum, mean, bayes };
inline constexpr std::array<FusionDetector, 5> kFusionDetectors{FusionDetector::laser, FusionDetector::camera,
                                                                FusionDetector::maximum, FusionDetector::mean,
                                                                FusionDetector::bayes};
inline constexpr std::array<config::RoiMethod, 2> kRoiMethods{config::RoiMethod::fixed,
                                                              config::RoiMethod::adaptive};

// "Laser", "Camera", "Maximum", "Mean", "Bayes" as the paper heads its columns.
[[nodiscard]] std::string_view detector_name(FusionDetector detector);
// "fixed-size" or "adaptive".
[[nodiscard]] std::string_view method_name(config::RoiMethod method);

// The probability `detector` gives a cluster. The camera alone needs P_camera (else
// std::invalid_argument); the fusion rules without P_camera give P_laser.
[[nodiscard]] double detector_probability(FusionDetector detector, double p_laser,
                                          std::optional<double> p_camera);

// One projection method on one data set.
struct FusionEvaluation {
  config::RoiMethod method = config::RoiMethod::adaptive;
  double threshold = 0.5;
  std::size_t clusters = 0;  // all clusters of the data set
  std::size_t humans = 0;    // of them human
  std::size_t seen = 0;      // clusters with P_camera: the ones Tables 7 and 8 count
  std::size_t seen_humans = 0;
  std::vector<int> seen_labels;  // of the seen clusters, in data-set order
  // Per detector (kFusionDetectors order): the seen clusters' probabilities and their counts.
  std::array<std::vector<double>, 5> seen_probabilities;
  std::array<ConfusionCounts, 5> seen_counts;
  // Every cluster, unseen ones with P_laser under every rule; the camera column is empty here.
  std::array<ConfusionCounts, 5> all_counts;

  [[nodiscard]] const ConfusionCounts& counts(FusionDetector detector) const {
    return seen_counts[static_cast<std::size_t>(detector)];
  }
};

// Throws std::invalid_argument for a threshold outside [0, 1] or a label other than +-1.
[[nodiscard]] FusionEvaluation evaluate_fusion(std::span<const FusionSample> samples,
                                               config::RoiMethod method, double threshold = 0.5);

struct PaperFusionResult {
  double precision = 0.0;
  double recall = 0.0;
  double specificity = 0.0;
};
// Tables 7 (gym_moving) and 8 (outdoor_moving) of the paper; nullopt for other scenarios (the paper
// evaluated fusion on the two moving scenarios only).
[[nodiscard]] std::optional<PaperFusionResult> paper_fusion_result(sim::ScenarioKind scenario,
                                                                   config::RoiMethod method,
                                                                   FusionDetector detector);

struct PaperFusionDataset {
  std::size_t clusters = 0;
  std::size_t humans = 0;
};
// Table 4 of the paper: the clusters the camera saw with each method.
[[nodiscard]] std::optional<PaperFusionDataset> paper_table4(sim::ScenarioKind scenario,
                                                             config::RoiMethod method);

// One row per detector: precision, recall, specificity and F1 (each with the paper's figure beside
// it when `paper` names a scenario of Tables 7 and 8; its F1 derived from its precision and recall),
// then TP, FP, TN, FN.
[[nodiscard]] Table fusion_table(const std::string& name, const std::string& title,
                                 const FusionEvaluation& evaluation, std::optional<sim::ScenarioKind> paper);

// The data sets of both methods (Table 4 layout) with the paper's beside them.
[[nodiscard]] Table fusion_dataset_table(const std::string& name, const std::string& title,
                                         std::span<const FusionEvaluation> methods,
                                         std::optional<sim::ScenarioKind> paper);

// Every cluster of the scans (unseen ones keep P_laser): the laser alone against each rule, per method.
[[nodiscard]] Table whole_scan_table(const std::string& name, const std::string& title,
                                     std::span<const FusionEvaluation> methods);

// Per method and range band (0-4, 4-6, 6-8, 8-10, 10-12.5, 12.5+ m, the last beyond the paper's
// fixed window): the seen humans, the share of them each sensor alone calls human, the seen
// non-humans and how many of them the camera calls human. Throws as evaluate_fusion.
[[nodiscard]] Table range_table(const std::string& name, const std::string& title,
                                std::span<const FusionSample> samples, double threshold = 0.5);

}  // namespace ugvwatch::evaluation
