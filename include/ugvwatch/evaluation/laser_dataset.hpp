// Labelled laser clusters for training and evaluating the laser classifier: simulated scenarios are
// rendered, segmented and labelled with the simulator's ground truth.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ugvwatch/evaluation/progress.hpp"
#include "ugvwatch/laser/context_features.hpp"
#include "ugvwatch/laser/feature_matrix.hpp"
#include "ugvwatch/laser/features.hpp"
#include "ugvwatch/laser/segmentation.hpp"

namespace ugvwatch::evaluation {

// A scanner other than the scenario's own UTM-30LX-EW: `steps_per_turn` steps per revolution
// (ARES), `beam_count` beams starting at `first_bearing_rad`, readings up to `max_range_m`.
struct ScannerModel {
  int steps_per_turn = 1440;
  std::size_t beam_count = 1081;
  double first_bearing_rad = -2.356194490192345;  // -135 deg
  double max_range_m = 60.0;
};

// How a simulated run departs from the scenario as built, so that one training set can cover
// robots that carry the scanner lower, tilted, or a scanner of another resolution.
struct SensorVariation {
  double extra_pitch_rad = 0.0;          // added to the scenario's mounting pitch (nose down +)
  std::optional<double> mount_height_m;  // replaces the scenario's scan-plane height
  std::optional<ScannerModel> scanner;   // replaces the UTM-30LX-EW geometry
  // The robot's own structure at the edges of the field of view, which scanners mounted on a robot
  // commonly see and the simulator does not model: per edge, with probability 0.7, a flat plate
  // 0.1-0.8 m away covering 2-20 beams, fixed for the run. Labelled not human.
  bool self_hits = false;

  [[nodiscard]] std::string describe() const;
};

struct ScenarioRun {
  std::string scene = "gym_static";  // one of scene_names() (training_scenes.hpp)
  std::uint64_t seed = 1;
  std::size_t scans = 100;
  // Every stride-th scan of the sensor's stream is used: consecutive 25 ms scans are nearly the same
  // picture, so a stride buys more distinct poses per scan rendered.
  std::size_t stride = 1;
  SensorVariation variation;

  [[nodiscard]] std::string describe() const;
};

// Where a sample came from: the run (index into the runs it was built from) and the scan in it.
struct SampleOrigin {
  std::uint32_t run = 0;
  std::uint32_t scan = 0;
  friend bool operator==(const SampleOrigin&, const SampleOrigin&) = default;
};

// Clusters with their basis features, centroid distance and context in their scan (from which every
// feature set is derived without segmenting again), their labels (+1 human, -1 not) and origins.
class LaserDataset {
 public:
  LaserDataset() = default;

  void add(const laser::BasisFeatures& basis, double distance_m, const laser::ClusterContext& context,
           int label, SampleOrigin origin);
  // Appends every sample of `other`; its run numbers are shifted by `run_offset`.
  void append(const LaserDataset& other, std::uint32_t run_offset = 0);
  void add_scans(std::size_t count) { scans_ += count; }

  [[nodiscard]] std::size_t size() const { return labels_.size(); }
  [[nodiscard]] std::size_t positives() const;
  [[nodiscard]] std::size_t scans() const { return scans_; }
  [[nodiscard]] std::span<const int> labels() const { return labels_; }
  [[nodiscard]] std::span<const SampleOrigin> origins() const { return origins_; }
  [[nodiscard]] const laser::BasisFeatures& basis(std::size_t i) const { return basis_[i]; }
  [[nodiscard]] double distance_m(std::size_t i) const { return distance_[i]; }
  [[nodiscard]] const laser::ClusterContext& context(std::size_t i) const { return context_[i]; }

  // The feature matrix of `set`, one row per sample, as LaserDetector computes it.
  [[nodiscard]] laser::FeatureMatrix features(laser::FeatureSet set) const;

 private:
  std::vector<laser::BasisFeatures> basis_;
  std::vector<double> distance_;
  std::vector<laser::ClusterContext> context_;
  std::vector<int> labels_;
  std::vector<SampleOrigin> origins_;
  std::size_t scans_ = 0;
};

// Renders each run (seeded, so the same runs give the same data set), segments every scan with
// `segmentation`, labels each cluster with sim::label_cluster and records its features and context. Throws
// std::invalid_argument for a run with zero scans or stride, an unknown scene or an invalid variation.
// `observe`, when set, also sees every labelled cluster with the scan it came from (for the
// cutout network's training set, which needs the range profile around the cluster).
using ClusterObserver =
    std::function<void(const Scan& scan, const laser::Cluster& cluster, int label, SampleOrigin origin)>;
[[nodiscard]] LaserDataset build_simulated_dataset(std::span<const ScenarioRun> runs,
                                                   const laser::SegmentationParams& segmentation,
                                                   const ProgressFn& progress = {},
                                                   const ClusterObserver& observe = {});

}  // namespace ugvwatch::evaluation
