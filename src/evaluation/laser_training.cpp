#include "ugvwatch/evaluation/laser_training.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "ugvwatch/laser/training.hpp"

namespace ugvwatch::evaluation {

LaserDataset dataset_from_recording(const LabelledRecording& recording,
                                    const laser::SegmentationParams& segmentation, std::uint32_t run,
                                    double match_radius_m) {
  laser::Segmenter segmenter(segmentation);
  std::vector<laser::Cluster> clusters;
  std::vector<laser::ClusterContext> contexts;
  std::vector<double> scratch;
  LaserDataset out;
  for (std::size_t s = 0; s < recording.scans.size(); ++s) {
    const Scan& scan = recording.scans[s];
    const ScanLabels* labels = find_labels(recording.labels, scan, static_cast<double>(scan.host_ns) * 1e-9);
    if (labels == nullptr) continue;
    out.add_scans(1);
    segmenter.segment(scan, clusters);
    laser::compute_context_features(scan, clusters, contexts);
    for (std::size_t i = 0; i < clusters.size(); ++i) {
      const laser::Cluster& c = clusters[i];
      const ClusterLabel label = label_cluster(c, *labels, match_radius_m);
      if (label == ClusterLabel::unknown) continue;
      out.add(laser::detail::compute_basis_features(c.points, laser::BasisMask{}.set(), scratch), c.range_m,
              contexts[i], label == ClusterLabel::human ? 1 : -1, {run, static_cast<std::uint32_t>(s)});
    }
  }
  return out;
}

LabelledRecording recording_from_extracted(const RealScanFile& file, const LabelRegion& region) {
  LabelledRecording out;
  out.name = file.source;
  for (const RealScan& scan : file.scans) {
    if (!scan.legs) continue;
    out.scans.push_back(scan.scan);
    out.labels.push_back(labels_from_legs(scan, region));
  }
  return out;
}

LaserTrainingResult train_laser(const LaserTrainingPlan& plan, const ProgressFn& progress) {
  laser::validate(plan.segmentation);
  laser::validate(plan.boosting);
  if (plan.runs.empty() && plan.recordings.empty()) {
    throw std::invalid_argument("train-laser: nothing to train on (no scenario runs, no recordings)");
  }
  LaserDataset data = build_simulated_dataset(plan.runs, plan.segmentation, progress);
  for (std::size_t r = 0; r < plan.recordings.size(); ++r) {
    const auto run = static_cast<std::uint32_t>(plan.runs.size() + r);
    const LaserDataset recorded = dataset_from_recording(plan.recordings[r], plan.segmentation, run);
    if (progress) {
      progress(fmt::format("recording {}: {} labelled scans, {} clusters, {} human", plan.recordings[r].name,
                           recorded.scans(), recorded.size(), recorded.positives()));
    }
    data.append(recorded);
  }
  if (progress)
    progress(fmt::format("training set: {} scans, {} clusters, {} human", data.scans(), data.size(),
                         data.positives()));

  FeatureSetComparison comparison;
  if (plan.compare_feature_sets) {
    comparison =
        compare_feature_sets(data, kAllFeatureSets, plan.boosting, {plan.folds, plan.seed}, progress);
  }
  if (progress)
    progress(fmt::format("training the {} model on all {} clusters", laser::to_string(plan.feature_set),
                         data.size()));
  laser::TrainingParams params;
  params.feature_set = plan.feature_set;
  params.boosting = plan.boosting;
  params.seed = plan.seed;
  laser::Model model = laser::train_model(data.features(plan.feature_set), data.labels(), params);
  return {std::move(data), std::move(comparison), std::move(model)};
}

}  // namespace ugvwatch::evaluation
