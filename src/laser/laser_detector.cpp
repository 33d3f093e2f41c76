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
  }
  const auto row = extractor_.size();
  const auto n = clusters_.size();
  // Sized with the clusters' storage, for the most clusters: no allocation once warm.
  if (scores_.size() < std::max(most, n)) {
    scores_.resize(std::max(most, n));
    features_.resize(scores_.size() * row);
  }
  resize_keeping_storage(out, n, spare_detections_);
  const std::span<double> features(features_.data(), n * row);
  for (std::size_t i = 0; i < n; ++i) {
    // A copy into storage made for the largest cluster: no allocation (a swap would move the
    // segmenter's storage here and leave it to grow again).
    out[i].cluster = clusters_[i];
    extractor_.compute(out[i].cluster, features.subspan(i * row, row));
  }
  // All clusters of the scan at once: the trees are read once per scan, not once per cluster.
  model_.classifier().score_rows(features, row, std::span<double>(scores_.data(), n));
  for (std::size_t i = 0; i < n; ++i) {
    out[i].score = scores_[i];
    out[i].probability = model_.platt().probability(out[i].score);
  }
}

}  // namespace ugvwatch::laser
