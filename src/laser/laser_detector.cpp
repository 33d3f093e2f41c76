#include "ugvwatch/laser/laser_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "kept_storage.hpp"

namespace ugvwatch::laser {

LaserDetector::LaserDetector(LaserClassifier classifier, SegmentationParams segmentation)
    : classifier_(std::move(classifier)), segmenter_(segmentation) {
  const auto add_extractor = [&](const MemberClassifier& m) {
    auto& e = extractors_.emplace_back();
    if (const auto* model = std::get_if<Model>(&m)) {
      e.emplace(model->feature_set(), model->used_features());
      feature_width_ = std::max(feature_width_, e->size());
      context_ = context_ || uses_context(model->feature_set());
    }
  };
  std::visit(
      [&](const auto& c) {
        using T = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<T, Ensemble>) {
          for (const auto& m : c.members) add_extractor(m.classifier);
        } else {
          add_extractor(MemberClassifier(c));
        }
      },
      classifier_);
}

std::vector<LaserDetection> LaserDetector::detect(const Scan& scan) {
  std::vector<LaserDetection> out;
  detect(scan, out);
  return out;
}

void LaserDetector::detect(const Scan& scan, std::vector<LaserDetection>& out) {
  segment(scan, out);
  classify(scan, out);
}

void LaserDetector::segment(const Scan& scan, std::vector<LaserDetection>& out) {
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
    features_.resize(most * feature_width_);
    boosted_.resize(most);
  }
  resize_keeping_storage(out, clusters_.size(), spare_detections_);
  // A copy into storage made for the largest cluster: no allocation (a swap would move the
  // segmenter's storage here and leave it to grow again).
  for (std::size_t i = 0; i < clusters_.size(); ++i) {
    out[i].cluster = clusters_[i];
    out[i].score = 0.0;
    out[i].probability = 0.0;
  }
}

void LaserDetector::classify(const Scan& scan, std::vector<LaserDetection>& out) {
  if (out.size() != clusters_.size())
    throw std::logic_error("laser: classify() of detections that are not the last segment()'s");
  // The context needs every cluster of the scan, so it is computed once for all of them (and for
  // all boosted members of an ensemble that read it). It reads the segmenter's copy of the
  // clusters, not `out`, whose clusters the camera stage may be reading meanwhile.
  if (context_) compute_context_features(scan, clusters_, contexts_);
  if (auto* model = std::get_if<Model>(&classifier_)) {
    score_boosted(*model, *extractors_[0], out);
  } else if (auto* cnn = std::get_if<CnnModel>(&classifier_)) {
    if (cnn->info().form == CutoutForm::cluster) {
      score_cluster_windows(scan, *cnn, out);
    } else {
      score_point_windows(scan, *cnn, out);
    }
  } else {
    auto& members = std::get<Ensemble>(classifier_).members;
    mixed_.assign(out.size(), 0.0);
    for (std::size_t m = 0; m < members.size(); ++m) {
      score_member(scan, members[m].classifier, m, out);
      for (std::size_t i = 0; i < out.size(); ++i) mixed_[i] += members[m].weight * out[i].probability;
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
      const double p = std::clamp(mixed_[i], 1e-12, 1.0 - 1e-12);
      out[i].probability = mixed_[i];
      out[i].score = std::log(p / (1.0 - p));
    }
  }
}

void LaserDetector::score_member(const Scan& scan, MemberClassifier& model, std::size_t member,
                                 std::vector<LaserDetection>& out) {
  if (auto* boosted = std::get_if<Model>(&model)) {
    score_boosted(*boosted, *extractors_[member], out);
  } else if (auto& cnn = std::get<CnnModel>(model); cnn.info().form == CutoutForm::cluster) {
    score_cluster_windows(scan, cnn, out);
  } else {
    score_point_windows(scan, cnn, out);
  }
}

void LaserDetector::score_boosted(const Model& model, FeatureExtractor& extractor,
                                  std::vector<LaserDetection>& out) {
  // All of the scan's feature rows first, then each tree over all of them (BoostedClassifier).
  const std::size_t width = extractor.size();
  const bool context = uses_context(extractor.feature_set());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto row = std::span(features_).subspan(i * width, width);
    if (context) {
      extractor.compute(out[i].cluster, contexts_[i], row);
    } else {
      extractor.compute(out[i].cluster, row);
    }
  }
  model.classifier().score_rows(features_, width, out.size(), boosted_);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].score = boosted_[i];
    out[i].probability = model.platt().probability(out[i].score);
  }
}

void LaserDetector::score_cluster_windows(const Scan& scan, CnnModel& model, std::vector<LaserDetection>& out) {
  const std::size_t points = model.info().cutout.points;
  windows_.resize(out.size() * points);
  outputs_.resize(out.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    make_cutout(scan, out[i].cluster.bearing_rad, out[i].cluster.range_m, model.info().cutout,
                std::span(windows_).subspan(i * points, points));
  }
  model.run(windows_, out.size(), outputs_);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].score = outputs_[i];
    out[i].probability = model.info().platt.probability(out[i].score);
  }
}

// Every stride-th reading of a cluster gets a window centred on it; the network says whether the
// reading belongs to a person and where that person's centre lies. A cluster's score is the mean
// logit of its readings whose votes agree with the strongest vote (within the group radius), so
// a chair leg next to a person, whose readings vote for the chair, does not borrow the person's
// confidence, and one odd window does not decide a cluster.
void LaserDetector::score_point_windows(const Scan& scan, CnnModel& model, std::vector<LaserDetection>& out) {
  const CnnModelInfo& info = model.info();
  const std::size_t points = info.cutout.points;
  owner_.clear();
  std::size_t windows = 0;
  for (std::size_t c = 0; c < out.size(); ++c) windows += (out[c].cluster.indices.size() + info.voting.stride - 1) / info.voting.stride;
  windows_.resize(windows * points);
  outputs_.resize(windows * 3);
  std::size_t w = 0;
  for (std::size_t c = 0; c < out.size(); ++c) {
    const Cluster& cluster = out[c].cluster;
    for (std::size_t k = 0; k < cluster.indices.size(); k += info.voting.stride, ++w) {
      const Point2 p = cluster.points[k];
      make_cutout(scan, std::atan2(p.y, p.x), std::hypot(p.x, p.y), info.cutout,
                  std::span(windows_).subspan(w * points, points));
      owner_.push_back(c);
    }
  }
  model.run(windows_, windows, outputs_);
  std::size_t first = 0;
  for (std::size_t c = 0; c < out.size(); ++c) {
    const Cluster& cluster = out[c].cluster;
    std::size_t last = first;
    while (last < windows && owner_[last] == c) ++last;
    // The strongest vote of the cluster, then the mean logit of the votes near it.
    std::size_t best = first;
    for (std::size_t v = first; v < last; ++v) best = outputs_[3 * v] > outputs_[3 * best] ? v : best;
    const auto vote = [&](std::size_t v) {
      const Point2 p = cluster.points[(v - first) * info.voting.stride];
      const double bearing = std::atan2(p.y, p.x);
      const double along = outputs_[3 * v + 1];
      const double across = outputs_[3 * v + 2];
      return Point2{p.x + along * std::cos(bearing) - across * std::sin(bearing),
                    p.y + along * std::sin(bearing) + across * std::cos(bearing)};
    };
    const Point2 centre = vote(best);
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t v = first; v < last; ++v) {
      const Point2 p = vote(v);
      if (std::hypot(p.x - centre.x, p.y - centre.y) <= info.voting.group_radius_m) {
        sum += outputs_[3 * v];
        ++n;
      }
    }
    out[c].score = n > 0 ? sum / static_cast<double>(n) : outputs_[3 * best];
    out[c].probability = info.platt.probability(out[c].score);
    first = last;
  }
}

}  // namespace ugvwatch::laser
