#include "ugvwatch/evaluation/fusion_evaluation.hpp"

#include <fmt/format.h>

#include <limits>
#include <stdexcept>

#include "ugvwatch/fusion/fusion.hpp"

namespace ugvwatch::evaluation {

namespace {

constexpr std::size_t index_of(FusionDetector d) {
  return static_cast<std::size_t>(d);
}

void count(ConfusionCounts& c, bool predicted_human, int label) {
  if (label > 0) {
    ++(predicted_human ? c.true_positives : c.false_negatives);
  } else {
    ++(predicted_human ? c.false_positives : c.true_negatives);
  }
}

std::optional<config::FusionRule> rule_of(FusionDetector d) {
  switch (d) {
    case FusionDetector::maximum:
      return config::FusionRule::max;
    case FusionDetector::mean:
      return config::FusionRule::mean;
    case FusionDetector::bayes:
      return config::FusionRule::bayes;
    case FusionDetector::laser:
    case FusionDetector::camera:
      break;
  }
  return std::nullopt;
}

double f1_of(double precision, double recall) {
  return precision + recall > 0 ? 2 * precision * recall / (precision + recall) : 0.0;
}

std::string table_reference(sim::ScenarioKind kind, config::RoiMethod method) {
  return fmt::format("Table {}({})", kind == sim::ScenarioKind::gym_moving ? 7 : 8,
                     method == config::RoiMethod::fixed ? 'a' : 'b');
}

}  // namespace

std::string_view detector_name(FusionDetector detector) {
  switch (detector) {
    case FusionDetector::laser:
      return "Laser";
    case FusionDetector::camera:
      return "Camera";
    case FusionDetector::maximum:
      return "Maximum";
    case FusionDetector::mean:
      return "Mean";
    case FusionDetector::bayes:
      return "Bayes";
  }
  return "?";
}

std::string_view method_name(config::RoiMethod method) {
  return method == config::RoiMethod::fixed ? "fixed-size" : "adaptive";
}

double detector_probability(FusionDetector detector, double p_laser, std::optional<double> p_camera) {
  switch (detector) {
    case FusionDetector::laser:
      return p_laser;
    case FusionDetector::camera:
      if (!p_camera) throw std::invalid_argument("fusion evaluation: the camera alone needs a P_camera");
      return *p_camera;
    case FusionDetector::maximum:
    case FusionDetector::mean:
    case FusionDetector::bayes:
      break;
  }
  return fusion::fuse(*rule_of(detector), p_laser, p_camera);
}

FusionEvaluation evaluate_fusion(std::span<const FusionSample> samples, config::RoiMethod method,
                                 double threshold) {
  if (!(threshold >= 0.0 && threshold <= 1.0))
    throw std::invalid_argument(fmt::format("fusion evaluation: threshold {} is outside [0, 1]", threshold));
  FusionEvaluation out;
  out.method = method;
  out.threshold = threshold;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const FusionSample& s = samples[i];
    if (s.label != 1 && s.label != -1)
      throw std::invalid_argument(
          fmt::format("fusion evaluation: label {} of sample {} is not +1 or -1", s.label, i));
    const std::optional<double> p_camera = s.opinion(method).p_camera;
    ++out.clusters;
    out.humans += s.label > 0 ? 1 : 0;
    if (p_camera) {
      ++out.seen;
      out.seen_humans += s.label > 0 ? 1 : 0;
      out.seen_labels.push_back(s.label);
    }
    for (const FusionDetector d : kFusionDetectors) {
      if (d == FusionDetector::camera && !p_camera) continue;
      const double p = detector_probability(d, s.p_laser, p_camera);
      count(out.all_counts[index_of(d)], p >= threshold, s.label);
      if (p_camera) {
        out.seen_probabilities[index_of(d)].push_back(p);
        count(out.seen_counts[index_of(d)], p >= threshold, s.label);
      }
    }
  }
  return out;
}

std::optional<PaperFusionResult> paper_fusion_result(sim::ScenarioKind scenario, config::RoiMethod method,
                                                     FusionDetector detector) {
  // Columns laser, camera, maximum, mean, Bayes; the paper's mean and Bayes agree at threshold 0.5.
  using Row = std::array<PaperFusionResult, 5>;
  static constexpr Row gym_fixed{{{0.9929, 0.9261, 0.9628},
                                  {0.9985, 0.9133, 0.9921},
                                  {0.9926, 0.9815, 0.9586},
                                  {0.9982, 0.9458, 0.9901},
                                  {0.9982, 0.9458, 0.9901}}};
  static constexpr Row gym_adaptive{{{0.9844, 0.9072, 0.9712},
                                     {0.9954, 0.9568, 0.9905},
                                     {0.9844, 0.9927, 0.9665},
                                     {0.9988, 0.9520, 0.9976},
                                     {0.9988, 0.9520, 0.9976}}};
  static constexpr Row outdoor_fixed{{{0.8622, 0.6943, 0.9654},
                                      {0.8717, 0.8315, 0.9618},
                                      {0.8551, 0.9117, 0.9518},
                                      {0.9963, 0.7983, 0.9999},
                                      {0.9963, 0.7983, 0.9999}}};
  static constexpr Row outdoor_adaptive{{{0.8502, 0.6438, 0.9687},
                                         {0.8642, 0.8752, 0.9620},
                                         {0.8155, 0.9301, 0.9419},
                                         {0.9858, 0.8295, 0.9967},
                                         {0.9858, 0.8295, 0.9967}}};
  const bool fixed = method == config::RoiMethod::fixed;
  switch (scenario) {
    case sim::ScenarioKind::gym_moving:
      return (fixed ? gym_fixed : gym_adaptive)[index_of(detector)];
    case sim::ScenarioKind::outdoor_moving:
      return (fixed ? outdoor_fixed : outdoor_adaptive)[index_of(detector)];
    case sim::ScenarioKind::gym_static:
    case sim::ScenarioKind::walls_and_cylinders:
      break;
  }
  return std::nullopt;
}

std::optional<PaperFusionDataset> paper_table4(sim::ScenarioKind scenario, config::RoiMethod method) {
  const bool fixed = method == config::RoiMethod::fixed;
  switch (scenario) {
    case sim::ScenarioKind::gym_moving:
      return fixed ? PaperFusionDataset{12686, 10780} : PaperFusionDataset{18504, 12531};
    case sim::ScenarioKind::outdoor_moving:
      return fixed ? PaperFusionDataset{27261, 6480} : PaperFusionDataset{30543, 6611};
    case sim::ScenarioKind::gym_static:
    case sim::ScenarioKind::walls_and_cylinders:
      break;
  }
  return std::nullopt;
}

Table fusion_table(const std::string& name, const std::string& title, const FusionEvaluation& evaluation,
                   std::optional<sim::ScenarioKind> paper) {
  const bool with_paper = paper && paper_fusion_result(*paper, evaluation.method, FusionDetector::laser);
  Table t;
  t.name = name;
  t.title = title;
  t.columns = {"detector", "precision"};
  if (with_paper) t.columns.push_back("paper");
  t.columns.push_back("recall");
  if (with_paper) t.columns.push_back("paper");
  t.columns.push_back("specificity");
  if (with_paper) t.columns.push_back("paper");
  t.columns.push_back("F1");
  if (with_paper) t.columns.push_back("paper");
  for (const char* c : {"TP", "FP", "TN", "FN"}) t.columns.emplace_back(c);

  for (const FusionDetector d : kFusionDetectors) {
    const ConfusionCounts& c = evaluation.counts(d);
    // A plain value rather than an optional: GCC 12 cannot see that an engaged optional is initialised.
    const PaperFusionResult p =
        with_paper ? paper_fusion_result(*paper, evaluation.method, d).value_or(PaperFusionResult{})
                   : PaperFusionResult{};
    std::vector<std::string> row{std::string(detector_name(d)), percent(c.precision())};
    if (with_paper) row.push_back(percent(p.precision));
    row.push_back(percent(c.recall()));
    if (with_paper) row.push_back(percent(p.recall));
    row.push_back(percent(c.specificity()));
    if (with_paper) row.push_back(percent(p.specificity));
    row.push_back(percent(c.f1()));
    if (with_paper) row.push_back(percent(f1_of(p.precision, p.recall)) + "*");
    for (const std::size_t n : {c.true_positives, c.false_positives, c.true_negatives, c.false_negatives})
      row.push_back(std::to_string(n));
    t.rows.push_back(std::move(row));
  }
  t.note = fmt::format(
      "{} of {} clusters seen by the camera ({} human); a cluster is human at probability >= {:.2f}.",
      evaluation.seen, evaluation.clusters, evaluation.seen_humans, evaluation.threshold);
  if (with_paper) {
    t.note += fmt::format(
        " Paper: {} of Fotiadis et al. 2013 (real data); *: the paper gives no F1, derived "
        "from its precision and recall.",
        table_reference(*paper, evaluation.method));
  }
  return t;
}

Table fusion_dataset_table(const std::string& name, const std::string& title,
                           std::span<const FusionEvaluation> methods,
                           std::optional<sim::ScenarioKind> paper) {
  Table t;
  t.name = name;
  t.title = title;
  t.columns = {"method", "clusters in the scans", "human", "seen by the camera", "human", "share seen"};
  const bool with_paper = paper && paper_table4(*paper, config::RoiMethod::fixed);
  if (with_paper) {
    t.columns.push_back("paper: seen");
    t.columns.push_back("paper: human");
  }
  for (const FusionEvaluation& e : methods) {
    std::vector<std::string> row{std::string(method_name(e.method)),
                                 std::to_string(e.clusters),
                                 std::to_string(e.humans),
                                 std::to_string(e.seen),
                                 std::to_string(e.seen_humans),
                                 percent(e.clusters > 0 ? double(e.seen) / double(e.clusters) : 0.0, 1)};
    if (with_paper) {
      const PaperFusionDataset p = *paper_table4(*paper, e.method);
      row.push_back(std::to_string(p.clusters));
      row.push_back(std::to_string(p.humans));
    }
    t.rows.push_back(std::move(row));
  }
  if (with_paper) t.note = "Paper: Table 4 of Fotiadis et al. 2013 (its scans: Table 3, at 8 Hz).";
  return t;
}

Table whole_scan_table(const std::string& name, const std::string& title,
                       std::span<const FusionEvaluation> methods) {
  Table t;
  t.name = name;
  t.title = title;
  t.columns = {"method", "detector", "precision", "recall", "specificity", "F1", "TP", "FP", "TN", "FN"};
  for (const FusionEvaluation& e : methods) {
    for (const FusionDetector d : kFusionDetectors) {
      if (d == FusionDetector::camera) continue;
      const ConfusionCounts& c = e.all_counts[index_of(d)];
      t.rows.push_back({std::string(method_name(e.method)), std::string(detector_name(d)),
                        percent(c.precision()), percent(c.recall()), percent(c.specificity()),
                        percent(c.f1()), std::to_string(c.true_positives), std::to_string(c.false_positives),
                        std::to_string(c.true_negatives), std::to_string(c.false_negatives)});
    }
  }
  if (!methods.empty()) {
    t.note = fmt::format(
        "Every cluster of the scans ({}, {} human); a cluster the camera did not see keeps P_laser under "
        "every rule.",
        methods.front().clusters, methods.front().humans);
  }
  return t;
}

Table range_table(const std::string& name, const std::string& title, std::span<const FusionSample> samples,
                  double threshold) {
  constexpr std::array<double, 6> lower{0.0, 4.0, 6.0, 8.0, 10.0, 12.5};
  Table t;
  t.name = name;
  t.title = title;
  t.columns = {"method",       "range",           "seen humans",           "camera recall",
               "laser recall", "seen non-humans", "camera false positives"};
  for (const config::RoiMethod method : kRoiMethods) {
    for (std::size_t b = 0; b < lower.size(); ++b) {
      const double upper = b + 1 < lower.size() ? lower[b + 1] : std::numeric_limits<double>::infinity();
      std::vector<FusionSample> band;
      for (const FusionSample& s : samples) {
        if (s.range_m >= lower[b] && s.range_m < upper) band.push_back(s);
      }
      const FusionEvaluation e = evaluate_fusion(band, method, threshold);
      const ConfusionCounts& camera = e.counts(FusionDetector::camera);
      const ConfusionCounts& laser = e.counts(FusionDetector::laser);
      const std::string range = b + 1 < lower.size() ? fmt::format("{:g}-{:g} m", lower[b], upper)
                                                     : fmt::format(">= {:g} m", lower[b]);
      const auto share = [&](std::size_t n) {
        return e.seen_humans > 0 ? percent(double(n) / double(e.seen_humans), 1) : std::string("n/a");
      };
      t.rows.push_back({std::string(method_name(method)), range, std::to_string(e.seen_humans),
                        share(camera.true_positives), share(laser.true_positives),
                        std::to_string(e.seen - e.seen_humans), std::to_string(camera.false_positives)});
    }
  }
  t.note = fmt::format("Range of the cluster's centroid from the laser; human at probability >= {:.2f}.",
                       threshold);
  return t;
}

}  // namespace ugvwatch::evaluation
