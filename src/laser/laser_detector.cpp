#include "ugvwatch/laser/laser_detector.hpp"

#include <algorithm>
#include <utility>

#include "kept_storage.hpp"

namespace ugvwatch::laser {

LaserDetector::LaserDetector(Model model, SegmentationParams segmentation)
    : model_(std::move(model)),
      segmenter_(segmentation),
      extractor_(model_.feature_set(), model_.used_features()),
      features_(extractor_.size()) {}

std::vector<LaserDetection> LaserDetector::detect(const Scan& scan) {
  std::vector<LaserDetection> out;
  detect(scan, out);
  return out;
}

void LaserDetector::detect(const Scan& scan, std::vector<LaserDetection>& out) {
  segmenter_.segment(scan, clusters_);
  const auto beams = scan.ranges_mm.size();
  const auto most = max_clusters(beams, segmenter_.params().min_points);
  if (beams > prepared_beams_ || out.capacity() < most) {
    prepared_beams_ = std::max(prepared_beams_, beams);
    prepare_storage(out, spare_detections_, most, [&](LaserDetection& d) {
      d.cluster.indices.reserve(prepared_beams_);
      d.cluster.points.reserve(prepared_beams_);
    });
    contexts_.reserve(most);
  }
  // The context needs every cluster of the scan, so it is computed once for all of them.
  const bool context = uses_context(extractor_.feature_set());
  if (context) compute_context_features(scan, clusters_, contexts_);
  resize_keeping_storage(out, clusters_.size(), spare_detections_);
  for (std::size_t i = 0; i < clusters_.size(); ++i) {
    // A copy into storage made for the largest cluster: no allocation (a swap would move the
    // segmenter's storage here and leave it to grow again).
    out[i].cluster = clusters_[i];
    if (context) {
      extractor_.compute(out[i].cluster, contexts_[i], features_);
    } else {
      extractor_.compute(out[i].cluster, features_);
    }
    out[i].score = model_.score(features_);
    out[i].probability = model_.platt().probability(out[i].score);
  }
}

}  // namespace ugvwatch::laser
