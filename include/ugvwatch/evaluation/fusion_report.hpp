// The fusion sections of `ugvwatch eval`: per simulated scenario the data sets of both projection
// methods (Table 4 layout), Tables 7 and 8 (laser, camera, maximum, mean, Bayes) beside the paper's,
// the whole-scan counts and the DET curves (Figs. 8 and 9); then the calibration of both sensors
// before and after Platt scaling. Adds to a Report and writes its PNG files into the output directory.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "ugvwatch/evaluation/fusion_dataset.hpp"
#include "ugvwatch/evaluation/fusion_evaluation.hpp"
#include "ugvwatch/evaluation/metrics.hpp"
#include "ugvwatch/evaluation/progress.hpp"
#include "ugvwatch/evaluation/report.hpp"
#include "ugvwatch/laser/calibration.hpp"

namespace ugvwatch::evaluation {

// The uncalibrated mappings that Platt scaling is compared with in the reliability diagrams.
// Laser: the logistic correction of boosting, 1 / (1 + exp(-2 s)) (the paper's A = -2, b = 0 of
// section 6.1). SVM: the plain logistic sigmoid of the score, 1 / (1 + exp(-s)).
inline constexpr laser::PlattParams kLaserLogisticCorrection{-2.0, 0.0};
inline constexpr laser::PlattParams kSvmPlainSigmoid{-1.0, 0.0};

struct FusionEvaluationPlan {
  std::vector<FusionRun> runs;  // one section each
  FusionSetup setup;
  double threshold = 0.5;  // probability at or above: human, for every detector
};

// Probabilities with their labels (+1 human, -1 not), for reliability diagrams.
struct LabelledProbabilities {
  std::vector<double> probabilities;
  std::vector<int> labels;
  void append(const LabelledProbabilities& other);
};

// The camera's P_out of every cluster `method` saw, recomputed as `platt` of its window's score.
[[nodiscard]] LabelledProbabilities camera_probabilities(std::span<const FusionSample> samples,
                                                         config::RoiMethod method,
                                                         const laser::PlattParams& platt);
// The same with a sigmoid fitted on this data (laser::fit_platt), two-fold over the two halves of
// the run's scans: each half is scored by the fit on the other, so no cluster is scored by a fit
// that saw it, and the split is in time because consecutive scans look alike. Throws
// std::invalid_argument when a half lacks a class.
[[nodiscard]] LabelledProbabilities refitted_camera_probabilities(std::span<const FusionSample> samples,
                                                                  config::RoiMethod method);
// P_laser of every cluster, recomputed as `platt` of its score.
[[nodiscard]] LabelledProbabilities laser_probabilities(std::span<const FusionSample> samples,
                                                        const laser::PlattParams& platt);

// Builds each run's data set (the slow part: see build_fusion_dataset) and writes
// det_fusion_<scene>_<fixed|adaptive>.png and reliability_fusion_{laser,camera_fixed,
// camera_adaptive}.png into out_dir. Throws std::runtime_error when a file cannot be written and
// what build_fusion_dataset throws.
void add_fusion_evaluation(Report& report, const std::filesystem::path& out_dir,
                           const FusionEvaluationPlan& plan, const ProgressFn& progress = {});

}  // namespace ugvwatch::evaluation
