#include "ugvwatch/evaluation/laser_report.hpp"

#include <fmt/format.h>

#include "ugvwatch/evaluation/laser_evaluation.hpp"
#include "ugvwatch/evaluation/metrics.hpp"
#include "ugvwatch/evaluation/plot.hpp"
#include "ugvwatch/laser/laser_detector.hpp"
#include "ugvwatch/sim/scenarios.hpp"

namespace ugvwatch::evaluation {

namespace {

Table det_summary_table(const std::string& name,
                        const std::vector<std::pair<std::string, std::vector<DetPoint>>>& curves) {
  Table t;
  t.name = name;
  t.columns = {"curve", "miss rate at FPR 1e-3", "at FPR 1e-2", "at FPR 1e-1"};
  for (const auto& [label, curve] : curves) {
    t.rows.push_back({label, percent(miss_rate_at(curve, 1e-3)), percent(miss_rate_at(curve, 1e-2)),
                      percent(miss_rate_at(curve, 1e-1))});
  }
  return t;
}

Table calibration_table(const std::string& name,
                        const std::vector<std::pair<std::string, std::vector<ReliabilityBin>>>& series) {
  Table t;
  t.name = name;
  t.columns = {"data", "clusters", "expected calibration error"};
  for (const auto& [label, bins] : series) {
    std::size_t n = 0;
    for (const auto& b : bins) n += b.count;
    t.rows.push_back({label, std::to_string(n), fmt::format("{:.4f}", expected_calibration_error(bins))});
  }
  return t;
}

void add_scenario_tables(Report& report, const std::filesystem::path& out_dir,
                         const LaserEvaluationPlan& plan, std::vector<ReliabilitySeries>& reliability,
                         const ProgressFn& progress) {
  report.heading(2, "Table 2: laser feature sets per scenario (simulated)");
  std::optional<laser::LaserDetector> detector;
  if (plan.model) detector.emplace(*plan.model, plan.segmentation);
  for (const ScenarioRun& run : plan.scenarios) {
    const std::string& key = run.scene;
    const std::optional<sim::ScenarioKind> kind = sim::scenario_from_string(run.scene);
    if (progress) progress("scenario " + run.describe());
    const LaserDataset data = build_simulated_dataset(std::span(&run, 1), plan.segmentation, progress);
    const FeatureSetComparison cmp =
        compare_feature_sets(data, kAllFeatureSets, plan.boosting, plan.cv, progress);
    report.heading(3, sim::scene_title(run.scene));
    report.table(table2("table2_" + key, run.describe(), cmp, kind));

    DetPlot det;
    det.title = "DET, " + sim::scene_title(run.scene) + " (simulated, cross-validated)";
    std::vector<std::pair<std::string, std::vector<DetPoint>>> curves;
    for (const auto& r : cmp.results) {
      curves.emplace_back(paper_column_name(r.set), det_curve(r.held_out_scores, cmp.labels));
      det.series.push_back({curves.back().first, curves.back().second});
    }
    const std::string png = "det_" + key + ".png";
    write_det_plot(out_dir / png, det);
    report.table(det_summary_table("det_" + key, curves));
    report.image(png, det.title);

    if (detector) {
      // The shipped model has not seen these scenes (other seeds): its probabilities are out of sample.
      std::vector<double> probabilities;
      const laser::FeatureMatrix x = data.features(plan.model->feature_set());
      for (std::size_t i = 0; i < x.rows(); ++i) probabilities.push_back(plan.model->probability(x.row(i)));
      reliability.push_back(
          {sim::scene_title(run.scene), reliability_bins(probabilities, data.labels(), 10)});
    }
  }
}

void add_real_data(Report& report, const std::filesystem::path& out_dir, const LaserEvaluationPlan& plan,
                   std::vector<ReliabilitySeries>& reliability, const ProgressFn& progress) {
  const std::filesystem::path& dir = *plan.real_dir;
  const auto load = [&](const char* file) {
    const std::filesystem::path path = dir / file;
    if (!std::filesystem::exists(path)) throw std::runtime_error(path.string() + ": missing");
    if (progress) progress(std::string("reading ") + file);
    RealScanFile f = read_real_scans(path);
    for (const auto& e : f.errors) {
      if (progress) progress("skipped: " + e);
    }
    return f;
  };
  laser::LaserDetector detector(*plan.model, plan.segmentation);
  RealDataResults results;
  LabelledScores scores;
  for (const char* name : {"positive_1", "positive_6"}) {
    const RealScanFile extracted = load((std::string(name) + "_extracted.jsonl.gz").c_str());
    results.recall.push_back(evaluate_legs(detector, extracted, plan.real, &scores));
    const RealScanFile raw = load((std::string(name) + ".jsonl.gz").c_str());
    results.arcs.push_back(count_arc_detections(detector, raw, plan.real));
  }
  results.negatives.push_back(
      evaluate_negative(detector, load("negative_2_left_scan.jsonl.gz"), plan.real, &scores));

  report.heading(2, "The model on the real recordings, cluster by cluster");
  report.paragraph("Model: `" + plan.model_name +
                   "`. When the model was trained on these recordings (the shipped one is), these figures are "
                   "in-sample and say nothing of a new room: the held-out figures are those of the nested time folds "
                   "(\"Real recordings: nested run/time folds\").");
  report.table(real_data_table(results, plan.real));

  DetPlot det;
  det.title = "DET, real scans (legs in the arc vs. clusters of the empty rooms and the arc)";
  det.min_miss = 1e-2;
  const std::vector<DetPoint> curve = det_curve(scores.scores, scores.labels);
  det.series.push_back({plan.model_name, curve});
  write_det_plot(out_dir / "det_real.png", det);
  std::size_t positives = 0;
  for (int l : scores.labels) positives += l > 0 ? 1 : 0;
  report.paragraph(
      fmt::format("DET on real clusters: positives are the clusters in the arc that cover a labelled leg "
                  "({}), negatives are "
                  "the other clusters in the arc and every cluster of the empty-room recording ({}).",
                  positives, scores.labels.size() - positives));
  report.table(det_summary_table("det_real", {{"simulator-trained model", curve}}));
  report.image("det_real.png", det.title);
  reliability.push_back({"real scans", reliability_bins(scores.probabilities, scores.labels, 10)});
}

}  // namespace

void add_laser_evaluation(Report& report, const std::filesystem::path& out_dir,
                          const LaserEvaluationPlan& plan, const ProgressFn& progress) {
  std::filesystem::create_directories(out_dir);
  std::vector<ReliabilitySeries> reliability;
  if (!plan.scenarios.empty()) add_scenario_tables(report, out_dir, plan, reliability, progress);
  if (plan.model && plan.real_dir) add_real_data(report, out_dir, plan, reliability, progress);
  if (!reliability.empty()) {
    report.heading(2, "Calibration of the model");
    report.paragraph(
        "Reliability of P_laser from `" + plan.model_name +
        "` (10 equal bins): on the simulated scenarios above (scenes the model was not trained on) "
        "and on the real clusters of the DET above.");
    std::vector<std::pair<std::string, std::vector<ReliabilityBin>>> series;
    for (const auto& s : reliability) series.emplace_back(s.label, s.bins);
    report.table(calibration_table("calibration", series));
    ReliabilityPlot plot;
    plot.title = "Reliability of P_laser";
    plot.series = reliability;
    write_reliability_plot(out_dir / "reliability.png", plot);
    report.image("reliability.png", plot.title);
  }
}

}  // namespace ugvwatch::evaluation
