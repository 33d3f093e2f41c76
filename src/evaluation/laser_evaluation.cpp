#include "ugvwatch/evaluation/laser_evaluation.hpp"

#include <fmt/format.h>

namespace ugvwatch::evaluation {

std::optional<PaperLaserResult> paper_table2(sim::ScenarioKind kind, laser::FeatureSet set) {
  using laser::FeatureSet;
  const auto pick = [set](PaperLaserResult basis, PaperLaserResult dist, PaperLaserResult proposed) {
    return set == FeatureSet::basis ? basis : set == FeatureSet::basis_dist ? dist : proposed;
  };
  switch (kind) {
    case sim::ScenarioKind::gym_static:
      return pick({0.9525, 0.8860, 0.9975}, {0.9889, 0.9867, 0.9994}, {0.9786, 0.9696, 0.9988});
    case sim::ScenarioKind::gym_moving:
      return pick({0.8667, 0.8466, 0.9827}, {0.9126, 0.9014, 0.9886}, {0.8975, 0.8857, 0.9866});
    case sim::ScenarioKind::outdoor_moving:
      return pick({0.7684, 0.5993, 0.9797}, {0.7683, 0.6336, 0.9783}, {0.7897, 0.6611, 0.9800});
    case sim::ScenarioKind::walls_and_cylinders:
      return std::nullopt;
  }
  return std::nullopt;
}

std::string paper_column_name(laser::FeatureSet set) {
  switch (set) {
    case laser::FeatureSet::basis:
      return "Basis";
    case laser::FeatureSet::basis_dist:
      return "Basis + DIST";
    case laser::FeatureSet::proposed:
      return "Proposed";
    case laser::FeatureSet::proposed_context:
      return "Proposed + context";
  }
  return std::string(laser::to_string(set));
}

FeatureSetComparison compare_feature_sets(const LaserDataset& data, std::span<const laser::FeatureSet> sets,
                                          const laser::BoostingParams& boosting,
                                          const laser::CrossValidationParams& cv,
                                          const ProgressFn& progress) {
  FeatureSetComparison out;
  out.folds = cv.folds;
  out.scans = data.scans();
  out.samples = data.size();
  out.positives = data.positives();
  out.labels.assign(data.labels().begin(), data.labels().end());
  for (const laser::FeatureSet set : sets) {
    if (progress) {
      progress(fmt::format("cross-validating {} ({} folds, {} clusters, {} human)", laser::to_string(set),
                           cv.folds, out.samples, out.positives));
    }
    const laser::CrossValidationReport report =
        laser::cross_validate(data.features(set), data.labels(), boosting, cv);
    out.results.push_back({set, report.total, report.held_out_scores});
  }
  return out;
}

Table table2(const std::string& name, const std::string& title, const FeatureSetComparison& comparison,
             std::optional<sim::ScenarioKind> paper) {
  Table t;
  t.name = name;
  t.title = title;
  t.columns.push_back("metric");
  for (const auto& r : comparison.results) t.columns.push_back(paper_column_name(r.set));
  std::vector<PaperLaserResult> paper_values;
  if (paper) {
    for (const auto& r : comparison.results) {
      if (auto p = paper_table2(*paper, r.set)) {
        paper_values.push_back(*p);
        t.columns.push_back("paper: " + paper_column_name(r.set));
      }
    }
  }
  const auto f1 = [](double p, double r) { return p + r > 0 ? 2 * p * r / (p + r) : 0.0; };
  const struct {
    const char* label;
    double (ConfusionCounts::*ours)() const;
    double (*theirs)(const PaperLaserResult&);
  } metrics[] = {
      {"Precision", &ConfusionCounts::precision, [](const PaperLaserResult& p) { return p.precision; }},
      {"Recall", &ConfusionCounts::recall, [](const PaperLaserResult& p) { return p.recall; }},
      {"Specificity", &ConfusionCounts::specificity, [](const PaperLaserResult& p) { return p.specificity; }},
      {"F1", &ConfusionCounts::f1, nullptr},
  };
  for (const auto& m : metrics) {
    std::vector<std::string> row{m.label};
    for (const auto& r : comparison.results) row.push_back(percent((r.counts.*m.ours)()));
    for (const auto& p : paper_values) {
      row.push_back(m.theirs != nullptr ? percent(m.theirs(p)) : percent(f1(p.precision, p.recall)) + "*");
    }
    t.rows.push_back(std::move(row));
  }
  t.note =
      fmt::format("{} scans, {} clusters, {} human; stratified {}-fold cross-validation, score > 0 is human.",
                  comparison.scans, comparison.samples, comparison.positives, comparison.folds);
  if (!paper_values.empty()) t.note += " *: the paper gives no F1; derived from its precision and recall.";
  return t;
}

}  // namespace ugvwatch::evaluation
