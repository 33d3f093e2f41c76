#include "ugvwatch/evaluation/real_corpus.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "ugvwatch/evaluation/real_scans.hpp"

namespace ugvwatch::evaluation {

namespace {

// "positive_1_extracted.jsonl.gz" -> "positive_1_extracted"
std::string stem_of(const std::filesystem::path& path) {
  std::string name = path.filename().string();
  for (const char* suffix : {".gz", ".jsonl"})
    if (name.ends_with(suffix)) name.resize(name.size() - std::string_view(suffix).size());
  return name;
}

std::optional<std::filesystem::path> sibling(const std::filesystem::path& dir, const std::string& stem) {
  for (const char* suffix : {".jsonl.gz", ".jsonl"}) {
    const auto p = dir / (stem + suffix);
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec)) return p;
  }
  return std::nullopt;
}

// Contiguous time blocks of equal length over [first, last].
std::size_t block_of(double t, double first, double last, std::size_t blocks) {
  if (!(last > first)) return 0;
  const auto b =
      static_cast<std::size_t>(std::floor((t - first) / (last - first) * static_cast<double>(blocks)));
  return std::min(b, blocks - 1);
}

RealCorpusRecording segment_recording(const RealScanFile& file, bool people, const OccupancyMap* clutter,
                                      const laser::SegmentationParams& segmentation,
                                      const RealCorpusOptions& o, double first_t, double last_t) {
  RealCorpusRecording out;
  out.name = stem_of(file.source);
  out.people = people;
  laser::Segmenter segmenter(segmentation);
  std::vector<laser::Cluster> clusters;
  std::vector<laser::ClusterContext> contexts;
  std::vector<double> scratch;
  for (const RealScan& real : file.scans) {
    if (people && !real.legs) continue;
    RealCorpusScan scan;
    scan.t_s = real.t_s;
    scan.block = block_of(real.t_s, first_t, last_t, o.blocks);
    ScanLabels labels;
    if (people) {
      labels = labels_from_legs(real, o.arc);
      scan.legs = labels.humans;
    }
    segmenter.segment(real.scan, clusters);
    laser::compute_context_features(real.scan, clusters, contexts);
    for (std::size_t i = 0; i < clusters.size(); ++i) {
      const laser::Cluster& c = clusters[i];
      RealClusterSample sample;
      sample.basis = laser::detail::compute_basis_features(c.points, laser::BasisMask{}.set(), scratch);
      sample.distance_m = c.range_m;
      sample.context = contexts[i];
      sample.centroid = c.centroid;
      sample.in_arc = people && o.arc.contains(c.centroid);
      if (!people) {
        sample.label = -1;
      } else {
        switch (label_cluster(c, labels, o.match_radius_m)) {
          case ClusterLabel::human:
            sample.label = 1;
            break;
          case ClusterLabel::not_human:
            sample.label = -1;
            break;
          case ClusterLabel::unknown:
            if (clutter != nullptr && clutter->is_static(c)) {
              sample.label = -1;
              ++out.mined_static;
            } else {
              ++out.left_out;
            }
            break;
        }
      }
      if (o.observe) o.observe(out.name, scan.block, real.scan, c, sample);
      scan.clusters.push_back(sample);
    }
    if (o.keep_scans) scan.scan = real.scan;
    out.scans.push_back(std::move(scan));
  }
  return out;
}

std::pair<double, double> time_span(const RealScanFile& file) {
  double first = std::numeric_limits<double>::infinity();
  double last = -first;
  for (const auto& s : file.scans) {
    first = std::min(first, s.t_s);
    last = std::max(last, s.t_s);
  }
  return {first, last};
}

}  // namespace

RealCorpus load_real_corpus(const std::filesystem::path& dir, const laser::SegmentationParams& segmentation,
                            const RealCorpusOptions& options, const ProgressFn& progress) {
  if (options.blocks == 0) throw std::invalid_argument("real corpus: blocks must be at least 1");
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string stem = stem_of(entry.path());
    if (entry.path().filename().string().find(".jsonl") == std::string::npos) continue;
    if (stem.ends_with("_extracted") || stem.starts_with("negative_")) files.push_back(entry.path());
  }
  if (ec) throw std::invalid_argument(fmt::format("{}: {}", dir.string(), ec.message()));
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw std::invalid_argument(dir.string() + ": no *_extracted.jsonl[.gz] or negative_*.jsonl[.gz] files");

  RealCorpus corpus;
  corpus.blocks = options.blocks;
  for (const auto& path : files) {
    const std::string stem = stem_of(path);
    const bool people = stem.ends_with("_extracted");
    const RealScanFile file = read_real_scans(path);
    corpus.errors.insert(corpus.errors.end(), file.errors.begin(), file.errors.end());
    auto [first, last] = time_span(file);
    std::optional<OccupancyMap> clutter;
    if (people) {
      // The whole recording, not only its labelled scans, maps the clutter and spans its time.
      if (const auto raw_path =
              sibling(dir, stem.substr(0, stem.size() - std::string_view("_extracted").size()))) {
        const RealScanFile raw = read_real_scans(*raw_path);
        corpus.errors.insert(corpus.errors.end(), raw.errors.begin(), raw.errors.end());
        clutter.emplace(options.statics);
        for (const auto& s : raw.scans) clutter->add(s.scan);
        std::tie(first, last) = time_span(raw);
      }
    }
    corpus.recordings.push_back(
        segment_recording(file, people, clutter ? &*clutter : nullptr, segmentation, options, first, last));
    if (progress) {
      const auto& r = corpus.recordings.back();
      std::size_t clusters = 0;
      std::size_t legs = 0;
      for (const auto& s : r.scans) {
        clusters += s.clusters.size();
        legs += s.legs.size();
      }
      progress(fmt::format(
          "real {}: {} scans, {} clusters, {} labelled legs, {} clutter clusters mined, {} left out", r.name,
          r.scans.size(), clusters, legs, r.mined_static, r.left_out));
    }
  }
  return corpus;
}

LaserDataset real_training_set(const RealCorpus& corpus, const BlockFilter& blocks, std::uint32_t first_run) {
  LaserDataset out;
  for (std::size_t r = 0; r < corpus.recordings.size(); ++r) {
    const auto& rec = corpus.recordings[r];
    for (std::size_t s = 0; s < rec.scans.size(); ++s) {
      const auto& scan = rec.scans[s];
      if (!blocks.takes(scan.block)) continue;
      out.add_scans(1);
      for (const auto& c : scan.clusters) {
        if (c.label == 0) continue;
        out.add(c.basis, c.distance_m, c.context, c.label,
                {first_run + static_cast<std::uint32_t>(r), static_cast<std::uint32_t>(s)});
      }
    }
  }
  return out;
}

void ScanLevelScores::append(const ScanLevelScores& other) {
  leg_best.insert(leg_best.end(), other.leg_best.begin(), other.leg_best.end());
  empty_p.insert(empty_p.end(), other.empty_p.begin(), other.empty_p.end());
  arc_negative_p.insert(arc_negative_p.end(), other.arc_negative_p.begin(), other.arc_negative_p.end());
  labelled_p.insert(labelled_p.end(), other.labelled_p.begin(), other.labelled_p.end());
  labels.insert(labels.end(), other.labels.begin(), other.labels.end());
  empty_scans += other.empty_scans;
  people_scans += other.people_scans;
}

std::size_t ScanLevelScores::legs_found(double threshold) const {
  return static_cast<std::size_t>(
      std::count_if(leg_best.begin(), leg_best.end(), [&](double p) { return p >= threshold; }));
}

std::size_t ScanLevelScores::false_humans(double threshold) const {
  return static_cast<std::size_t>(
      std::count_if(empty_p.begin(), empty_p.end(), [&](double p) { return p >= threshold; }));
}

double ScanLevelScores::found(double threshold) const {
  if (leg_best.empty()) return 0.0;
  return static_cast<double>(legs_found(threshold)) / static_cast<double>(leg_best.size());
}

double ScanLevelScores::false_per_scan(double threshold) const {
  if (empty_scans == 0) return 0.0;
  return static_cast<double>(false_humans(threshold)) / static_cast<double>(empty_scans);
}

double ScanLevelScores::threshold_for_false_rate(double target) const {
  std::vector<double> sorted = empty_p;
  std::sort(sorted.begin(), sorted.end(), std::greater<>());
  const auto allowed = static_cast<std::size_t>(std::floor(target * static_cast<double>(empty_scans) + 1e-9));
  if (allowed >= sorted.size()) return 0.0;
  return std::min(1.0, std::nextafter(sorted[allowed], 2.0));
}

std::vector<DetPoint> ScanLevelScores::det() const {
  std::vector<double> thresholds = empty_p;
  thresholds.insert(thresholds.end(), leg_best.begin(), leg_best.end());
  std::sort(thresholds.begin(), thresholds.end(), std::greater<>());
  thresholds.erase(std::unique(thresholds.begin(), thresholds.end()), thresholds.end());
  std::vector<double> legs = leg_best;
  std::vector<double> empty = empty_p;
  std::sort(legs.begin(), legs.end(), std::greater<>());
  std::sort(empty.begin(), empty.end(), std::greater<>());
  std::vector<DetPoint> out;
  std::size_t found_legs = 0;
  std::size_t false_humans = 0;
  for (const double t : thresholds) {
    if (t < 0.0) break;  // legs without a cluster near them are never found
    while (found_legs < legs.size() && legs[found_legs] >= t) ++found_legs;
    while (false_humans < empty.size() && empty[false_humans] >= t) ++false_humans;
    DetPoint p;
    p.threshold = t;
    p.false_positive_rate =
        empty_scans ? static_cast<double>(false_humans) / static_cast<double>(empty_scans) : 0.0;
    p.miss_rate =
        legs.empty() ? 0.0 : 1.0 - static_cast<double>(found_legs) / static_cast<double>(legs.size());
    out.push_back(p);
  }
  return out;
}

namespace {

// The scan-level measures of the scans taken, with `probabilities(scan, p)` giving P of each of a
// scan's clusters in their order.
template <typename Probabilities>
ScanLevelScores score_scans(const RealCorpus& corpus, const BlockFilter& blocks,
                            Probabilities&& probabilities) {
  ScanLevelScores out;
  std::vector<double> p;
  for (const auto& rec : corpus.recordings) {
    for (const auto& scan : rec.scans) {
      if (!blocks.takes(scan.block)) continue;
      p.clear();
      probabilities(scan, p);
      for (std::size_t i = 0; i < scan.clusters.size(); ++i) {
        if (scan.clusters[i].label == 0) continue;
        out.labelled_p.push_back(p[i]);
        out.labels.push_back(scan.clusters[i].label);
      }
      if (!rec.people) {
        ++out.empty_scans;
        out.empty_p.insert(out.empty_p.end(), p.begin(), p.end());
        continue;
      }
      ++out.people_scans;
      for (const auto& leg : scan.legs) {
        double best = -1.0;
        for (std::size_t i = 0; i < scan.clusters.size(); ++i)
          if (laser::distance(scan.clusters[i].centroid, leg) <= kFoundRadiusM) best = std::max(best, p[i]);
        out.leg_best.push_back(best);
      }
      for (std::size_t i = 0; i < scan.clusters.size(); ++i)
        if (scan.clusters[i].label == -1 && scan.clusters[i].in_arc) out.arc_negative_p.push_back(p[i]);
    }
  }
  return out;
}

}  // namespace

ScanLevelScores score_corpus(const RealCorpus& corpus, const BlockFilter& blocks, const laser::Model& model) {
  const auto set = model.feature_set();
  std::vector<double> features(laser::feature_count(set));
  return score_scans(corpus, blocks, [&](const RealCorpusScan& scan, std::vector<double>& p) {
    for (const auto& c : scan.clusters) {
      laser::expand_features(c.basis, c.distance_m, c.context, set, model.used_features(), features);
      p.push_back(model.probability(features));
    }
  });
}

ScanLevelScores score_corpus(const RealCorpus& corpus, const BlockFilter& blocks,
                             laser::LaserDetector& detector) {
  std::vector<laser::LaserDetection> detections;
  return score_scans(corpus, blocks, [&](const RealCorpusScan& scan, std::vector<double>& p) {
    if (scan.scan.ranges_mm.empty() && !scan.clusters.empty())
      throw std::invalid_argument("score_corpus: the corpus was loaded without its scans (keep_scans)");
    detector.detect(scan.scan, detections);
    // The same segmentation gives the same clusters in the same order; anything else is a mistake
    // of the caller that would pair legs with the wrong probabilities.
    bool same = detections.size() == scan.clusters.size();
    for (std::size_t i = 0; same && i < detections.size(); ++i)
      same = laser::distance(detections[i].cluster.centroid, scan.clusters[i].centroid) < 1e-9;
    if (!same)
      throw std::invalid_argument(fmt::format(
          "score_corpus: the detector found {} clusters where the corpus has {}: segment both alike",
          detections.size(), scan.clusters.size()));
    for (const auto& d : detections) p.push_back(d.probability);
  });
}

}  // namespace ugvwatch::evaluation
