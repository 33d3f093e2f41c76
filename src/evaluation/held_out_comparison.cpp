#include "ugvwatch/evaluation/held_out_comparison.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <ctime>
#include <map>
#include <stdexcept>

#include "ugvwatch/evaluation/metrics.hpp"
#include "ugvwatch/evaluation/plot.hpp"
#include "ugvwatch/evaluation/real_folds_report.hpp"
#include "ugvwatch/laser/laser_detector.hpp"

namespace ugvwatch::evaluation {

namespace {

// A model file's name has one extension: "block-3.cnn", "all.txt"; "block-3.cnn.log" is not one.
bool one_extension(const std::string& file) {
  const auto dot = file.find('.');
  return dot != std::string::npos && dot + 1 < file.size() && file.find('.', dot + 1) == std::string::npos;
}

// "block-3.cnn" -> 3; nullopt for any other name.
std::optional<std::size_t> block_of_name(const std::string& file) {
  constexpr std::string_view prefix = "block-";
  if (!file.starts_with(prefix) || !one_extension(file)) return std::nullopt;
  const auto dot = file.find('.', prefix.size());
  if (dot == std::string::npos || dot == prefix.size()) return std::nullopt;
  std::size_t k = 0;
  const char* first = file.data() + prefix.size();
  const char* last = file.data() + dot;
  const auto r = std::from_chars(first, last, k);
  if (r.ec != std::errc{} || r.ptr != last) return std::nullopt;
  return k;
}

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

const RealCorpusScan* densest_scan(const RealCorpus& corpus) {
  const RealCorpusScan* best = nullptr;
  for (const auto& rec : corpus.recordings)
    for (const auto& scan : rec.scans)
      if (best == nullptr || scan.clusters.size() > best->clusters.size()) best = &scan;
  return best;
}

// CPU time of one core per detection of `scan`, the median of five batches (the machine may be busy).
double ms_per_scan(laser::LaserDetector& detector, const Scan& scan, std::size_t repeats) {
  std::vector<laser::LaserDetection> out;
  for (int i = 0; i < 10; ++i) detector.detect(scan, out);
  const std::size_t batch = std::max<std::size_t>(1, repeats / 5);
  std::vector<double> batches;
  for (int b = 0; b < 5; ++b) {
    const double t0 = thread_cpu_ms();
    for (std::size_t i = 0; i < batch; ++i) detector.detect(scan, out);
    batches.push_back((thread_cpu_ms() - t0) / static_cast<double>(batch));
  }
  std::nth_element(batches.begin(), batches.begin() + 2, batches.end());
  return batches[2];
}

laser::LaserDetector detector_of(const std::filesystem::path& file,
                                 const laser::SegmentationParams& segmentation) {
  try {
    return laser::LaserDetector(laser::load_classifier(file), segmentation);
  } catch (const std::exception& e) {
    throw std::invalid_argument(fmt::format("{}: {}", file.string(), e.what()));
  }
}

// Every classifier's `all` model on the simulated runs, in one pass over the rendered scans: per run,
// the P of every person cluster (as legs) and of every other cluster (as false humans).
void score_simulated(const HeldOutComparisonPlan& plan, std::vector<ClassifierComparison>& results,
                     const ProgressFn& progress) {
  std::vector<std::size_t> which;
  std::vector<laser::LaserDetector> detectors;
  for (std::size_t c = 0; c < plan.classifiers.size(); ++c) {
    if (!plan.classifiers[c].all) continue;
    which.push_back(c);
    detectors.push_back(detector_of(*plan.classifiers[c].all, plan.segmentation));
    results[c].simulated.assign(plan.simulated.size(), {});
  }
  if (which.empty()) return;
  std::vector<std::vector<laser::LaserDetection>> detections(detectors.size());
  std::optional<SampleOrigin> current;
  std::size_t next_cluster = 0;
  const auto observe = [&](const Scan& scan, const laser::Cluster& cluster, int label, SampleOrigin origin) {
    if (!current || !(*current == origin)) {
      current = origin;
      next_cluster = 0;
      for (std::size_t d = 0; d < detectors.size(); ++d) detectors[d].detect(scan, detections[d]);
    }
    const std::size_t i = next_cluster++;
    for (std::size_t d = 0; d < detectors.size(); ++d) {
      if (i >= detections[d].size() ||
          laser::distance(detections[d][i].cluster.centroid, cluster.centroid) > 1e-9)
        throw std::invalid_argument(
            "held-out comparison: the detector's clusters are not the simulated scan's");
      auto& s = results[which[d]].simulated[origin.run];
      const double p = detections[d][i].probability;
      (label > 0 ? s.leg_best : s.empty_p).push_back(p);
      s.labelled_p.push_back(p);
      s.labels.push_back(label);
    }
  };
  (void)build_simulated_dataset(plan.simulated, plan.segmentation, progress, observe);
  for (const std::size_t c : which)
    for (std::size_t r = 0; r < plan.simulated.size(); ++r)
      results[c].simulated[r].empty_scans = plan.simulated[r].scans;
}

// The operating point the per-block table shows: the second target (0.05 by default) when there is one.
std::size_t middle_target(const HeldOutComparisonPlan& plan) {
  return plan.targets.size() > 1 ? 1 : 0;
}

std::string at_point(const HeldOutOperatingPoint& p) {
  return fmt::format("{:.3f} ({:.3f})", p.found_share(), p.false_share());
}

std::string sim_cell(const ScanLevelScores& s, const std::vector<double>& targets) {
  if (s.leg_best.empty()) return "no people in view";
  std::string out;
  for (std::size_t i = 0; i < targets.size(); ++i)
    out += fmt::format("{}{:.3f}", i == 0 ? "" : " / ", s.found(s.threshold_for_false_rate(targets[i])));
  return out;
}

}  // namespace

HeldOutClassifier find_held_out_classifier(std::string name, const std::filesystem::path& dir,
                                           std::size_t blocks) {
  HeldOutClassifier out;
  out.name = std::move(name);
  out.dir = dir;
  out.per_block.resize(blocks);
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.is_regular_file()) files.push_back(entry.path());
  if (ec)
    throw std::invalid_argument(fmt::format("--held-out {}: {}: {}", out.name, dir.string(), ec.message()));
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const std::string file = f.filename().string();
    if (file.starts_with("all.") && one_extension(file)) {
      if (out.all)
        throw std::invalid_argument(
            fmt::format("--held-out {}: {} holds two models for all blocks: {} and {}", out.name,
                        dir.string(), out.all->filename().string(), file));
      out.all = f;
      continue;
    }
    const auto k = block_of_name(file);
    if (!k) continue;
    if (*k >= blocks)
      throw std::invalid_argument(
          fmt::format("--held-out {}: {} is for block {}, but the real recordings are cut into {} "
                      "blocks (0 to {}; --held-out-blocks)",
                      out.name, f.string(), *k, blocks, blocks - 1));
    if (!out.per_block[*k].empty())
      throw std::invalid_argument(fmt::format("--held-out {}: {} holds two models for block {}: {} and {}",
                                              out.name, dir.string(), *k,
                                              out.per_block[*k].filename().string(), file));
    out.per_block[*k] = f;
  }
  for (std::size_t k = 0; k < blocks; ++k) {
    if (out.per_block[k].empty())
      throw std::invalid_argument(
          fmt::format("--held-out {}: {} has no block-{}.* (the model trained without block {})", out.name,
                      dir.string(), k, k));
  }
  return out;
}

double HeldOutOperatingPoint::found_share() const {
  return legs ? static_cast<double>(legs_found) / static_cast<double>(legs) : 0.0;
}

double HeldOutOperatingPoint::false_share() const {
  return empty_scans ? static_cast<double>(false_humans) / static_cast<double>(empty_scans) : 0.0;
}

HeldOutOperatingPoint held_out_operating_point(std::span<const ScanLevelScores> blocks, double target) {
  if (blocks.size() < 2) throw std::invalid_argument("held_out_operating_point: needs at least 2 blocks");
  HeldOutOperatingPoint out;
  out.target = target;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    ScanLevelScores others;
    for (std::size_t j = 0; j < blocks.size(); ++j)
      if (j != k) others.append(blocks[j]);
    const double t = others.threshold_for_false_rate(target);
    const auto& b = blocks[k];
    out.thresholds.push_back(t);
    out.found.push_back(b.found(t));
    out.false_per_scan.push_back(b.false_per_scan(t));
    out.legs += b.leg_best.size();
    out.legs_found += b.legs_found(t);
    out.empty_scans += b.empty_scans;
    out.false_humans += b.false_humans(t);
  }
  return out;
}

ScanLevelScores ClassifierComparison::pooled() const {
  ScanLevelScores out;
  for (const auto& b : blocks) out.append(b);
  return out;
}

std::vector<ClassifierComparison> compare_held_out(const HeldOutComparisonPlan& plan,
                                                   const ProgressFn& progress) {
  if (plan.corpus == nullptr) throw std::invalid_argument("held-out comparison: no real recordings");
  if (plan.classifiers.empty()) throw std::invalid_argument("held-out comparison: no classifiers");
  if (plan.targets.empty()) throw std::invalid_argument("held-out comparison: no false-rate targets");
  const RealCorpus& corpus = *plan.corpus;
  const RealCorpusScan* densest = densest_scan(corpus);
  std::vector<ClassifierComparison> results(plan.classifiers.size());
  for (std::size_t c = 0; c < plan.classifiers.size(); ++c) {
    const auto& classifier = plan.classifiers[c];
    if (classifier.per_block.size() != corpus.blocks)
      throw std::invalid_argument(
          fmt::format("held-out comparison: {} has models for {} blocks, the recordings {}", classifier.name,
                      classifier.per_block.size(), corpus.blocks));
    auto& r = results[c];
    r.name = classifier.name;
    for (std::size_t k = 0; k < corpus.blocks; ++k) {
      auto detector = detector_of(classifier.per_block[k], plan.segmentation);
      if (k == 0) r.kind = laser::classifier_kind(detector.classifier());
      r.blocks.push_back(score_corpus(corpus, BlockFilter::just(k), detector));
    }
    for (const double target : plan.targets) r.points.push_back(held_out_operating_point(r.blocks, target));
    const auto all = r.pooled();
    if (!all.labelled_p.empty())
      r.held_out_ece = expected_calibration_error(reliability_bins(all.labelled_p, all.labels, 10));
    if (densest != nullptr) r.densest_clusters = densest->clusters.size();
    if (plan.timing_repeats > 0 && densest != nullptr) {
      auto detector = detector_of(classifier.all.value_or(classifier.per_block[0]), plan.segmentation);
      r.ms_per_scan = ms_per_scan(detector, densest->scan, plan.timing_repeats);
    }
    if (progress) {
      const auto& p = r.points[middle_target(plan)];
      progress(
          fmt::format("held out: {} ({}): legs found {:.3f} at {:.3f} false humans per scan (target {:.2f})",
                      r.name, r.kind, p.found_share(), p.false_share(), p.target));
    }
  }
  if (!plan.simulated.empty()) score_simulated(plan, results, progress);
  return results;
}

void add_held_out_comparison(Report& report, const std::filesystem::path& out_dir,
                             const HeldOutComparisonPlan& plan,
                             const std::vector<ClassifierComparison>& results) {
  report.heading(2, "Classifiers side by side, held-out real blocks");
  const std::size_t densest_clusters = results.empty() ? 0 : results[0].densest_clusters;

  Table side;
  side.name = "held_out_side_by_side";
  side.title = "Legs found on held-out real time blocks (false humans per empty-room scan)";
  side.columns = {"classifier", "kind"};
  for (const double t : plan.targets) side.columns.push_back(fmt::format("at <= {:.2f} false/scan", t));
  side.columns.push_back("ECE, held-out clusters");
  side.columns.push_back(fmt::format("laser stage, densest real scan ({} clusters)", densest_clusters));
  for (const auto& r : results) {
    std::vector<std::string> row{r.name, r.kind};
    for (const auto& p : r.points) row.push_back(at_point(p));
    row.push_back(fmt::format("{:.3f}", r.held_out_ece));
    row.push_back(r.ms_per_scan ? fmt::format("{:.2f} ms", *r.ms_per_scan) : "");
    side.rows.push_back(std::move(row));
  }
  const auto legs = results.empty() || results[0].points.empty() ? 0 : results[0].points[0].legs;
  const auto scans = results.empty() || results[0].points.empty() ? 0 : results[0].points[0].empty_scans;
  side.note = fmt::format(
      "Block k of every real recording ({} blocks, contiguous in time) is scored by the classifier's "
      "model trained without it (block-k.* of its directory), run on whole scans as the daemon runs it; "
      "its threshold is the lowest at which the other blocks' held-out scores give at most the column's "
      "false humans per empty-room scan. Cells: legs found (of {}) and, in brackets, false humans per "
      "empty-room scan (of {}) at those thresholds. A leg is found when a cluster with P_laser >= "
      "threshold has its centroid within {:.1f} m of it; scan by scan, without the daemon's hysteresis. "
      "ECE: expected calibration error of P_laser over the labelled clusters of the held-out blocks "
      "(10 bins). Laser stage: CPU time of one core per scan (segmentation, scoring, probability), "
      "median of five batches, with the model for all blocks where there is one.",
      plan.corpus ? plan.corpus->blocks : 0, legs, scans, kFoundRadiusM);
  report.table(side);

  if (!results.empty()) {
    const std::size_t middle = middle_target(plan);
    Table per_block;
    per_block.name = "held_out_blocks";
    per_block.title =
        fmt::format("Per held-out block at <= {:.2f} false humans per scan", plan.targets[middle]);
    per_block.columns = {"held-out block"};
    for (const auto& r : results) per_block.columns.push_back(r.name);
    const std::size_t blocks = results[0].blocks.size();
    for (std::size_t k = 0; k < blocks; ++k) {
      std::vector<std::string> row{std::to_string(k)};
      for (const auto& r : results) {
        const auto& p = r.points[middle];
        row.push_back(
            fmt::format("{:.3f}, {:.3f} (t {:.3f})", p.found[k], p.false_per_scan[k], p.thresholds[k]));
      }
      per_block.rows.push_back(std::move(row));
    }
    per_block.note =
        "Cells: legs found, false humans per empty-room scan, and the threshold chosen on the other blocks.";
    report.table(per_block);
  }

  DetPlot det = false_humans_det_plot("Held-out real time blocks, every classifier");
  for (const auto& r : results) det.series.push_back({r.name, r.pooled().det()});
  write_det_plot(out_dir / "det_held_out.png", det);
  report.image("det_held_out.png", det.title);

  ReliabilityPlot reliability;
  reliability.title = "P_laser on held-out real clusters";
  for (const auto& r : results) {
    const auto all = r.pooled();
    if (!all.labelled_p.empty())
      reliability.series.push_back({r.name, reliability_bins(all.labelled_p, all.labels, 10)});
  }
  if (!reliability.series.empty()) {
    write_reliability_plot(out_dir / "reliability_held_out.png", reliability);
    report.image("reliability_held_out.png", reliability.title);
  }

  if (!plan.simulated.empty()) {
    Table sim;
    sim.name = "held_out_simulated";
    sim.title = "The models for all blocks on simulated scenes: person clusters found";
    sim.columns = {"classifier"};
    for (const auto& run : plan.simulated) sim.columns.push_back(run.describe());
    for (const auto& r : results) {
      if (r.simulated.empty()) continue;
      std::vector<std::string> row{r.name};
      for (const auto& s : r.simulated) row.push_back(sim_cell(s, plan.targets));
      sim.rows.push_back(std::move(row));
    }
    std::string targets;
    for (std::size_t i = 0; i < plan.targets.size(); ++i)
      targets += fmt::format("{}{:.2f}", i ? " / " : "", plan.targets[i]);
    sim.note = fmt::format(
        "Cells: the share of person clusters with P_laser at or above the threshold that gives at most {} "
        "other "
        "clusters per scan taking for people, each read off the scene's own curve (these scenes' seeds are "
        "none of "
        "the training runs'). Only classifiers with an all.* model are shown.",
        targets);
    report.table(sim);
  }
}

}  // namespace ugvwatch::evaluation
