// The laser detection module: scan -> clusters -> features -> score -> calibrated probability.
#pragma once

#include <vector>

#include "ugvwatch/laser/cluster.hpp"
#include "ugvwatch/laser/features.hpp"
#include "ugvwatch/laser/model.hpp"
#include "ugvwatch/laser/segmentation.hpp"
#include "ugvwatch/scan.hpp"

namespace ugvwatch::laser {

struct LaserDetection {
  Cluster cluster;
  double score = 0.0;        // boosted sum, positive = human
  double probability = 0.0;  // Platt-calibrated P_laser
};

class LaserDetector {
 public:
  LaserDetector(Model model, SegmentationParams segmentation = {});

  // One detection per cluster, in the order of the clusters (by bearing).
  [[nodiscard]] std::vector<LaserDetection> detect(const Scan& scan);
  // Same, reusing the storage of `out` (no allocation per scan after warm-up).
  void detect(const Scan& scan, std::vector<LaserDetection>& out);

  [[nodiscard]] const Model& model() const { return model_; }
  [[nodiscard]] const SegmentationParams& segmentation_params() const { return segmenter_.params(); }

 private:
  Model model_;
  Segmenter segmenter_;
  FeatureExtractor extractor_;
  std::vector<Cluster> clusters_;
  std::vector<LaserDetection> spare_detections_;  // storage of detections a scan had fewer of
  std::size_t prepared_beams_ = 0;                // the scan size the storage was made for
  std::vector<double> features_;  // one row per cluster, sized for the most clusters a scan can have
  std::vector<double> scores_;    // one per cluster
};

}  // namespace ugvwatch::laser
