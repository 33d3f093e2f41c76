// The real development recordings as training and evaluation see them (docs/evaluation.md, "Real
// scans"): every scan segmented once, every cluster with its features and label, every scan in a
// contiguous time block of its recording so that folds hold out whole stretches of time.
//
// Labels: in a recording with people (`<name>_extracted`), a cluster covering a labelled leg is a
// person, any other cluster in the people-only arc is not; outside the arc a cluster is not a
// person when it is fixed clutter (static_clutter.hpp: its place is occupied in most scans of the
// whole recording `<name>`), and unknown (left out) otherwise, since people may walk there. In an
// empty-room recording (`negative_*`) every cluster is not a person.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ugvwatch/evaluation/labels.hpp"
#include "ugvwatch/evaluation/laser_dataset.hpp"
#include "ugvwatch/evaluation/metrics.hpp"
#include "ugvwatch/evaluation/progress.hpp"
#include "ugvwatch/evaluation/static_clutter.hpp"
#include "ugvwatch/laser/context_features.hpp"
#include "ugvwatch/laser/features.hpp"
#include "ugvwatch/laser/laser_detector.hpp"
#include "ugvwatch/laser/model.hpp"
#include "ugvwatch/laser/segmentation.hpp"

namespace ugvwatch::evaluation {

// A leg counts as found when a reported human (a cluster centroid) lies this close: the measure of
// the daemon's datagrams that docs/evaluation.md uses.
inline constexpr double kFoundRadiusM = 0.5;

struct RealClusterSample {
  laser::BasisFeatures basis{};
  double distance_m = 0.0;
  laser::ClusterContext context;  // among all clusters of its scan, labelled or not
  laser::Point2 centroid;
  int label = 0;        // +1 person, -1 not a person, 0 unknown (never trained on)
  bool in_arc = false;  // in the people-only arc of a recording with people
};

struct RealCorpusScan {
  std::size_t block = 0;
  double t_s = 0.0;
  std::vector<RealClusterSample> clusters;
  std::vector<laser::Point2> legs;  // labelled legs (recordings with people)
  Scan scan;                        // the readings, with RealCorpusOptions::keep_scans only
};

struct RealCorpusRecording {
  std::string name;
  bool people = true;  // false: an empty-room recording
  std::vector<RealCorpusScan> scans;
  std::size_t mined_static = 0;  // clusters outside the arc taken as fixed clutter
  std::size_t left_out = 0;      // clusters outside the arc left out (they move or are rare)
};

// Sees every cluster as it is labelled, with the scan it came from and its recording's name.
using RealClusterObserver = std::function<void(const std::string& recording, std::size_t block, const Scan& scan,
                                               const laser::Cluster& cluster, const RealClusterSample& sample)>;

struct RealCorpusOptions {
  std::size_t blocks = 4;
  RealClusterObserver observe;  // optional
  LabelRegion arc = people_only_arc();
  double match_radius_m = kDefaultMatchRadiusM;
  StaticClutterParams statics;
  // Keep every scan's readings (RealCorpusScan::scan), for classifiers that score a scan as a whole
  // (the cutout networks, ensembles) rather than the clusters' features.
  bool keep_scans = false;
};

struct RealCorpus {
  std::size_t blocks = 0;
  std::vector<RealCorpusRecording> recordings;
  std::vector<std::string> errors;  // lines skipped while reading
};

// Reads every `*_extracted.jsonl[.gz]` (with its raw file beside it for the clutter map) and every
// `negative_*.jsonl[.gz]` of `dir`, in name order. Throws std::invalid_argument when it holds none.
[[nodiscard]] RealCorpus load_real_corpus(const std::filesystem::path& dir,
                                          const laser::SegmentationParams& segmentation,
                                          const RealCorpusOptions& options = {},
                                          const ProgressFn& progress = {});

// Which time blocks a use takes: all, or all but one (training of a fold), or one (its test).
struct BlockFilter {
  std::optional<std::size_t> only;
  std::vector<std::size_t> except;
  [[nodiscard]] static BlockFilter just(std::size_t block) { return {block, {}}; }
  [[nodiscard]] static BlockFilter all_but(std::vector<std::size_t> blocks) {
    return {std::nullopt, std::move(blocks)};
  }
  [[nodiscard]] bool takes(std::size_t block) const {
    return (!only || block == *only) && std::find(except.begin(), except.end(), block) == except.end();
  }
};

// The labelled clusters of the blocks taken, as training samples; origins: run = first_run +
// recording index, scan = scan index.
[[nodiscard]] LaserDataset real_training_set(const RealCorpus& corpus, const BlockFilter& blocks,
                                             std::uint32_t first_run = 0);

// What the daemon's datagrams would show, as a function of the threshold on P_laser: for every
// labelled leg the highest P of a cluster whose centroid lies within kFoundRadiusM, and the P of
// every cluster of the empty-room scans.
struct ScanLevelScores {
  std::vector<double> leg_best;  // -1 where no cluster lies near the leg
  std::vector<double> empty_p;   // clusters of empty-room scans
  std::size_t empty_scans = 0;
  std::vector<double> arc_negative_p;  // non-person clusters in the arc of the people recordings
  std::size_t people_scans = 0;
  // Every labelled cluster (people: +1, not people: -1), for the calibration of P_laser.
  std::vector<double> labelled_p;
  std::vector<int> labels;

  void append(const ScanLevelScores& other);
  [[nodiscard]] std::size_t legs_found(double threshold) const;    // legs with a cluster at p >= threshold
  [[nodiscard]] std::size_t false_humans(double threshold) const;  // empty-room clusters at p >= threshold
  [[nodiscard]] double found(double threshold) const;              // share of legs found
  [[nodiscard]] double false_per_scan(double threshold) const;     // humans per empty-room scan
  // The lowest threshold (of the scores seen) at which false_per_scan <= target; 1 if none.
  [[nodiscard]] double threshold_for_false_rate(double target) const;
  // Miss rate (1 - found) against false humans per scan (in DetPoint::false_positive_rate) at every
  // threshold where either changes, from the highest threshold down.
  [[nodiscard]] std::vector<DetPoint> det() const;
};

[[nodiscard]] ScanLevelScores score_corpus(const RealCorpus& corpus, const BlockFilter& blocks,
                                           const laser::Model& model);
// The same with any classifier, run on the scans as the daemon runs it: needs a corpus loaded with
// keep_scans and a detector with the corpus' segmentation. Throws std::invalid_argument otherwise
// (scans not kept, or the detector's clusters are not the corpus').
[[nodiscard]] ScanLevelScores score_corpus(const RealCorpus& corpus, const BlockFilter& blocks,
                                           laser::LaserDetector& detector);

}  // namespace ugvwatch::evaluation
