// Laser classifiers side by side (docs/evaluation.md, "Classifiers side by side in ugvwatch eval"):
// boosting (the paper's recipe and the tuned one), the cutout networks and ensembles, each with one
// model per real time block trained without that block, scored on the block it never saw; and the
// models trained on every block on simulated scenes. Every classifier is run as the daemon runs it
// (LaserDetector on whole scans), so the networks and ensembles are measured like boosting.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ugvwatch/evaluation/laser_dataset.hpp"
#include "ugvwatch/evaluation/progress.hpp"
#include "ugvwatch/evaluation/real_corpus.hpp"
#include "ugvwatch/evaluation/report.hpp"
#include "ugvwatch/laser/classifier.hpp"
#include "ugvwatch/laser/segmentation.hpp"

namespace ugvwatch::evaluation {

struct HeldOutClassifier {
  std::string name;
  std::filesystem::path dir;
  std::vector<std::filesystem::path> per_block;  // per_block[k]: trained without time block k
  std::optional<std::filesystem::path> all;      // trained on every block: simulated scenes, speed
};

// DIR/block-K.<any> for K = 0 .. blocks-1 (exactly one file each) and DIR/all.<any> when there is
// one; the files are read later, by load_classifier. Throws std::invalid_argument naming what is
// missing or doubled.
[[nodiscard]] HeldOutClassifier find_held_out_classifier(std::string name, const std::filesystem::path& dir,
                                                         std::size_t blocks);

// One operating point reached on held-out blocks: block k is counted at the lowest threshold at
// which the other blocks' held-out scores give at most `target` false humans per empty-room scan.
struct HeldOutOperatingPoint {
  double target = 0.0;
  std::vector<double> thresholds;  // per block
  std::vector<double> found;       // per block: share of its legs found
  std::vector<double> false_per_scan;
  std::size_t legs = 0, legs_found = 0, empty_scans = 0, false_humans = 0;
  [[nodiscard]] double found_share() const;
  [[nodiscard]] double false_share() const;
};
// Throws std::invalid_argument for fewer than 2 blocks.
[[nodiscard]] HeldOutOperatingPoint held_out_operating_point(std::span<const ScanLevelScores> blocks,
                                                             double target);

struct ClassifierComparison {
  std::string name;
  std::string kind;  // classifier_kind() of the block models
  std::vector<ScanLevelScores> blocks;
  std::vector<HeldOutOperatingPoint> points;  // one per target
  double held_out_ece = 0.0;                  // labelled clusters of the held-out blocks, pooled
  std::optional<double> ms_per_scan;          // laser stage on the densest real scan, one core
  std::size_t densest_clusters = 0;           // that scan's clusters
  std::vector<ScanLevelScores> simulated;     // per simulated run: person clusters, other clusters
  [[nodiscard]] ScanLevelScores pooled() const;
};

struct HeldOutComparisonPlan {
  const RealCorpus* corpus = nullptr;  // loaded with keep_scans, blocks as many as the models'
  laser::SegmentationParams segmentation;
  std::vector<HeldOutClassifier> classifiers;
  std::vector<double> targets{0.02, 0.05, 0.10};
  std::vector<ScenarioRun> simulated;  // scored with each classifier's `all` model
  std::size_t timing_repeats = 200;    // detections of the densest scan timed (0: no timing)
};

// Throws std::invalid_argument for a plan without corpus or classifiers, a corpus without its
// scans, or block counts that differ; load errors of a model file name the file.
[[nodiscard]] std::vector<ClassifierComparison> compare_held_out(const HeldOutComparisonPlan& plan,
                                                                 const ProgressFn& progress = {});

// The tables (side by side at every target, per block, simulated scenes), the DET plot with every
// classifier's pooled held-out curve and their reliability diagram, as `ugvwatch eval --held-out`
// prints them. Writes det_held_out.png and reliability_held_out.png into out_dir.
void add_held_out_comparison(Report& report, const std::filesystem::path& out_dir,
                             const HeldOutComparisonPlan& plan,
                             const std::vector<ClassifierComparison>& results);

}  // namespace ugvwatch::evaluation
