// The laser detection module: scan -> clusters -> score -> calibrated probability. The score is the
// boosted sum of the cluster's features (the paper), the logit of the cutout network (docs/laser.md,
// "The cutout network"), or for an ensemble the logit of its members' weighted mean probability.
#pragma once

#include <optional>
#include <vector>

#include "ugvwatch/laser/classifier.hpp"
#include "ugvwatch/laser/cluster.hpp"
#include "ugvwatch/laser/context_features.hpp"
#include "ugvwatch/laser/features.hpp"
#include "ugvwatch/laser/segmentation.hpp"
#include "ugvwatch/scan.hpp"

namespace ugvwatch::laser {

struct LaserDetection {
  Cluster cluster;
  double score = 0.0;        // boosted sum, network logit or ensemble logit; positive = human
  double probability = 0.0;  // Platt-calibrated P_laser
};

class LaserDetector {
 public:
  LaserDetector(LaserClassifier classifier, SegmentationParams segmentation = {});

  // One detection per cluster, in the order of the clusters (by bearing).
  [[nodiscard]] std::vector<LaserDetection> detect(const Scan& scan);
  // Same, reusing the storage of `out` (no allocation per scan after warm-up).
  void detect(const Scan& scan, std::vector<LaserDetection>& out);
  // detect() in its two halves, for a caller that runs other work on the clusters in between
  // (the camera stage, beside the scoring: docs/design.md, "A cycle on two cores"). segment()
  // sets every detection's cluster, with score and probability 0; classify() sets score and
  // probability of what the last segment() made, and reads the clusters only.
  void segment(const Scan& scan, std::vector<LaserDetection>& out);
  void classify(const Scan& scan, std::vector<LaserDetection>& out);

  [[nodiscard]] const LaserClassifier& classifier() const { return classifier_; }
  [[nodiscard]] const SegmentationParams& segmentation_params() const { return segmenter_.params(); }

 private:
  // Sets score and probability of every detection by one model; `member` picks its extractor.
  void score_member(const Scan& scan, MemberClassifier& model, std::size_t member,
                    std::vector<LaserDetection>& out);
  void score_boosted(const Model& model, FeatureExtractor& extractor, std::vector<LaserDetection>& out);
  void score_cluster_windows(const Scan& scan, CnnModel& model, std::vector<LaserDetection>& out);
  void score_point_windows(const Scan& scan, CnnModel& model, std::vector<LaserDetection>& out);

  LaserClassifier classifier_;
  Segmenter segmenter_;
  std::vector<std::optional<FeatureExtractor>> extractors_;  // per member; set for boosted ones
  std::vector<double> mixed_;                                // ensemble: the weighted sum so far
  std::vector<Cluster> clusters_;
  bool context_ = false;                          // whether a boosted model (or member) reads the context
  std::vector<ClusterContext> contexts_;          // of clusters_, when the model's set reads the context
  std::vector<LaserDetection> spare_detections_;  // storage of detections a scan had fewer of
  std::size_t prepared_beams_ = 0;                // the scan size the storage was made for
  std::size_t feature_width_ = 0;                 // the widest boosted member's feature vector
  std::vector<double> features_;                  // boosted: one row of feature_width_ or fewer per cluster
  std::vector<double> boosted_;                   // boosted: the scores of those rows
  std::vector<float> windows_;      // cutouts of one scan, one after the other
  std::vector<float> outputs_;      // the network's outputs for them
  std::vector<std::size_t> owner_;  // point form: the cluster of each window
};

}  // namespace ugvwatch::laser
