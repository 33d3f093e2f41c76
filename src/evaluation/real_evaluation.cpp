#include "ugvwatch/evaluation/real_evaluation.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <numbers>

namespace ugvwatch::evaluation {

namespace {

std::string stem(const std::string& source) {
  std::string name = std::filesystem::path(source).filename().string();
  for (const char* suffix : {".gz", ".jsonl"}) {
    const std::string s = suffix;
    if (name.size() > s.size() && name.ends_with(s)) name.resize(name.size() - s.size());
  }
  return name;
}

double ratio(std::size_t a, std::size_t b) {
  return b == 0 ? 0.0 : static_cast<double>(a) / static_cast<double>(b);
}

}  // namespace

void LabelledScores::add(double score, double probability, int label) {
  scores.push_back(score);
  probabilities.push_back(probability);
  labels.push_back(label);
}

double LegRecall::recall() const {
  return ratio(covered, leg_clusters);
}
double FalseHumans::per_scan() const {
  return ratio(detections, scans);
}
double FalseHumans::false_positive_rate() const {
  return ratio(detections, clusters);
}

LegRecall evaluate_legs(laser::LaserDetector& detector, const RealScanFile& extracted,
                        const RealEvaluationSettings& settings, LabelledScores* scores) {
  LegRecall out;
  out.name = stem(extracted.source);
  std::vector<laser::LaserDetection> detections;
  for (const RealScan& scan : extracted.scans) {
    if (!scan.legs) continue;
    ++out.scans;
    const ScanLabels labels = labels_from_legs(scan, settings.arc);
    detector.detect(scan.scan, detections);
    for (const laser::Point2& leg : labels.humans) {
      ++out.leg_clusters;
      for (const auto& d : detections) {
        if (d.probability >= settings.threshold && covers(d.cluster, leg, settings.match_radius_m)) {
          ++out.covered;
          break;
        }
      }
    }
    for (const auto& d : detections) {
      const bool in_arc = settings.arc.contains(d.cluster.centroid);
      if (in_arc && d.probability >= settings.threshold) ++out.detections_in_arc;
      if (scores == nullptr) continue;
      const ClusterLabel label = label_cluster(d.cluster, labels, settings.match_radius_m);
      if (label != ClusterLabel::unknown) {
        scores->add(d.score, d.probability, label == ClusterLabel::human ? 1 : -1);
      }
    }
  }
  return out;
}

ArcDetections count_arc_detections(laser::LaserDetector& detector, const RealScanFile& recording,
                                   const RealEvaluationSettings& settings) {
  ArcDetections out;
  out.name = stem(recording.source);
  std::vector<laser::LaserDetection> detections;
  for (const RealScan& scan : recording.scans) {
    ++out.scans;
    detector.detect(scan.scan, detections);
    out.clusters += detections.size();
    for (const auto& d : detections) {
      if (d.probability < settings.threshold) continue;
      ++(settings.arc.contains(d.cluster.centroid) ? out.in_arc : out.outside);
    }
  }
  return out;
}

FalseHumans evaluate_negative(laser::LaserDetector& detector, const RealScanFile& recording,
                              const RealEvaluationSettings& settings, LabelledScores* scores) {
  FalseHumans out;
  out.name = stem(recording.source);
  std::vector<laser::LaserDetection> detections;
  for (const RealScan& scan : recording.scans) {
    ++out.scans;
    detector.detect(scan.scan, detections);
    out.clusters += detections.size();
    for (const auto& d : detections) {
      if (d.probability >= settings.threshold) ++out.detections;
      if (scores != nullptr) scores->add(d.score, d.probability, -1);
    }
  }
  return out;
}

Table real_data_table(const RealDataResults& results, const RealEvaluationSettings& settings) {
  Table t;
  t.name = "real_data";
  t.title = "The model on the real recordings";
  t.columns = {"recording", "scans", "clusters", "measure", "value"};
  for (const auto& r : results.recall) {
    t.rows.push_back(
        {r.name, std::to_string(r.scans), "", "leg clusters in the arc", std::to_string(r.leg_clusters)});
    t.rows.push_back({r.name, std::to_string(r.scans), "", "recall (legs covered by a detected human)",
                      fmt::format("{} ({}/{})", percent(r.recall(), 1), r.covered, r.leg_clusters)});
  }
  for (const auto& a : results.arcs) {
    t.rows.push_back({a.name, std::to_string(a.scans), std::to_string(a.clusters),
                      "detected humans in the arc",
                      fmt::format("{} ({:.2f} per scan)", a.in_arc, ratio(a.in_arc, a.scans))});
    t.rows.push_back({a.name, std::to_string(a.scans), std::to_string(a.clusters),
                      "detected humans outside the arc (unlabelled)",
                      fmt::format("{} ({:.2f} per scan)", a.outside, ratio(a.outside, a.scans))});
  }
  for (const auto& n : results.negatives) {
    t.rows.push_back({n.name, std::to_string(n.scans), std::to_string(n.clusters), "false humans per scan",
                      fmt::format("{:.3f} ({} in total; {} of clusters)", n.per_scan(), n.detections,
                                  percent(n.false_positive_rate(), 2))});
  }
  constexpr double deg = 180.0 / std::numbers::pi;
  t.note = fmt::format(
      "A cluster is a detected human when P_laser >= {:.2f}. The arc is bearing {:.0f}..{:+.0f} deg, range < "
      "{:.0f} m; a "
      "leg counts as covered when a detected human's cluster has a point within {:.2f} m of the leg "
      "centroid.",
      settings.threshold, settings.arc.min_bearing_rad * deg, settings.arc.max_bearing_rad * deg,
      settings.arc.max_range_m, settings.match_radius_m);
  return t;
}

}  // namespace ugvwatch::evaluation
