#include "ugvwatch/evaluation/fusion_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <stdexcept>

#include "ugvwatch/evaluation/plot.hpp"
#include "ugvwatch/sim/scenarios.hpp"

namespace ugvwatch::evaluation {

namespace {

std::string paper_reference(std::optional<sim::ScenarioKind> kind) {
  if (kind == sim::ScenarioKind::gym_moving) return " (the paper's Table 7, Fig. 8)";
  if (kind == sim::ScenarioKind::outdoor_moving) return " (the paper's Table 8, Fig. 9)";
  return " (not in the paper's fusion experiments)";
}

bool has_both_classes(std::span<const int> labels) {
  const bool human = std::find(labels.begin(), labels.end(), 1) != labels.end();
  const bool other = std::find(labels.begin(), labels.end(), -1) != labels.end();
  return human && other;
}

struct DetRow {
  std::string label;
  std::vector<DetPoint> curve;
};

Table det_table(const std::string& name, const std::vector<DetRow>& rows) {
  Table t;
  t.name = name;
  t.columns = {"curve", "miss rate at FPR 1e-3", "at FPR 1e-2", "at FPR 1e-1"};
  for (const DetRow& r : rows) {
    t.rows.push_back({r.label, percent(miss_rate_at(r.curve, 1e-3)), percent(miss_rate_at(r.curve, 1e-2)),
                      percent(miss_rate_at(r.curve, 1e-1))});
  }
  return t;
}

// The DET curves of one scenario: a plot per method, one table for both.
void add_det(Report& report, const std::filesystem::path& out_dir, const std::string& scene,
             std::span<const FusionEvaluation> evaluations) {
  std::vector<DetRow> rows;
  std::vector<std::pair<std::string, std::string>> images;
  for (const FusionEvaluation& e : evaluations) {
    if (!has_both_classes(e.seen_labels)) {
      report.paragraph(fmt::format("No DET curve for the {} method: its seen clusters are of one class only.",
                                   method_name(e.method)));
      continue;
    }
    DetPlot plot;
    plot.title =
        fmt::format("DET, {}, {} projection (simulated)", sim::scene_title(scene), method_name(e.method));
    for (const FusionDetector d : kFusionDetectors) {
      std::vector<DetPoint> curve =
          det_curve(e.seen_probabilities[static_cast<std::size_t>(d)], e.seen_labels);
      rows.push_back({fmt::format("{}: {}", method_name(e.method), detector_name(d)), curve});
      plot.series.push_back({std::string(detector_name(d)), std::move(curve)});
    }
    const std::string png = fmt::format("det_fusion_{}_{}.png", scene,
                                        e.method == config::RoiMethod::fixed ? "fixed" : "adaptive");
    write_det_plot(out_dir / png, plot);
    images.emplace_back(png, plot.title);
  }
  if (rows.empty()) return;
  report.table(det_table("det_fusion_" + scene, rows));
  for (const auto& [png, caption] : images) report.image(png, caption);
}

void add_scenario(Report& report, const std::filesystem::path& out_dir, const FusionDataset& data,
                  double threshold) {
  const std::string& scene = data.run.scene;
  const std::optional<sim::ScenarioKind> kind = sim::scenario_from_string(scene);
  report.heading(3, sim::scene_title(scene) + paper_reference(kind));
  std::vector<FusionEvaluation> evaluations;
  for (const config::RoiMethod m : kRoiMethods)
    evaluations.push_back(evaluate_fusion(data.samples, m, threshold));

  report.table(fusion_dataset_table("fusion_data_" + scene,
                                    "Data sets: " + data.run.describe() + ", clusters the camera saw",
                                    evaluations, kind));
  for (const FusionEvaluation& e : evaluations) {
    const char letter = e.method == config::RoiMethod::fixed ? 'a' : 'b';
    report.table(fusion_table(
        fmt::format("fusion_{}_{}", scene, e.method == config::RoiMethod::fixed ? "fixed" : "adaptive"),
        fmt::format("({}) {} projection", letter, method_name(e.method)), e, kind));
  }
  report.table(
      whole_scan_table("fusion_all_" + scene, "Whole scans: every cluster, seen or not", evaluations));
  report.table(range_table("fusion_range_" + scene, "Each sensor alone by range (seen clusters)",
                           data.samples, threshold));
  add_det(report, out_dir, scene, evaluations);
}

std::string ece_of(const LabelledProbabilities& p) {
  if (p.labels.empty()) return "n/a";
  return fmt::format("{:.4f}", expected_calibration_error(reliability_bins(p.probabilities, p.labels, 10)));
}

// One sensor mapping measured on every run and on all runs together.
struct CalibrationRow {
  std::string sensor;
  std::string mapping;
  std::vector<LabelledProbabilities> per_run;
  LabelledProbabilities pooled;
};

void add_calibration(Report& report, const std::filesystem::path& out_dir,
                     std::span<const FusionDataset> data, const FusionSetup& setup) {
  const laser::PlattParams laser_platt = setup.laser_model->platt();
  const laser::PlattParams svm_platt = setup.svm.platt;
  std::vector<CalibrationRow> rows;
  const auto add_row = [&](std::string sensor, std::string mapping, auto&& probabilities_of) {
    CalibrationRow row{std::move(sensor), std::move(mapping), {}, {}};
    for (const FusionDataset& d : data) {
      row.per_run.push_back(probabilities_of(d));
      row.pooled.append(row.per_run.back());
    }
    rows.push_back(std::move(row));
  };
  add_row("laser", "logistic correction (A = -2, B = 0)",
          [&](const FusionDataset& d) { return laser_probabilities(d.samples, kLaserLogisticCorrection); });
  add_row("laser", fmt::format("Platt of the model (A = {:.3f}, B = {:.3f})", laser_platt.a, laser_platt.b),
          [&](const FusionDataset& d) { return laser_probabilities(d.samples, laser_platt); });
  for (const config::RoiMethod m : kRoiMethods) {
    const std::string sensor = fmt::format("camera, {}", method_name(m));
    add_row(sensor, "plain sigmoid (A = -1, B = 0)",
            [&](const FusionDataset& d) { return camera_probabilities(d.samples, m, kSvmPlainSigmoid); });
    add_row(sensor, fmt::format("Platt of the model (A = {:.3f}, B = {:.3f})", svm_platt.a, svm_platt.b),
            [&](const FusionDataset& d) { return camera_probabilities(d.samples, m, svm_platt); });
    add_row(sensor, "Platt refitted on these frames (two-fold over time)", [&](const FusionDataset& d) {
      // A scenario whose seen clusters lack a class in one half cannot be refitted: n/a.
      try {
        return refitted_camera_probabilities(d.samples, m);
      } catch (const std::invalid_argument&) {
        return LabelledProbabilities{};
      }
    });
  }

  report.heading(2, "Calibration of both sensors before and after Platt scaling (simulated)");
  report.paragraph(
      "Reliability of the probabilities on the fusion data sets above (10 equal bins). Laser: every cluster; "
      "camera: the clusters each method saw, P_out of the window the module's decision comes from. "
      "Expected calibration error (the count-weighted mean gap between predicted and observed frequency):");
  Table t;
  t.name = "calibration_fusion";
  t.columns = {"sensor", "mapping", "all scenarios"};
  for (const FusionDataset& d : data) t.columns.push_back(d.run.scene);
  t.columns.emplace_back("clusters");
  for (const CalibrationRow& r : rows) {
    std::vector<std::string> cells{r.sensor, r.mapping, ece_of(r.pooled)};
    for (const LabelledProbabilities& p : r.per_run) cells.push_back(ece_of(p));
    cells.push_back(std::to_string(r.pooled.labels.size()));
    t.rows.push_back(std::move(cells));
  }
  t.note = "n/a: no seen clusters, or (refitted) a half of the scans without both classes.";
  report.table(t);

  const auto plot = [&](const std::string& png, const std::string& title, std::size_t first,
                        std::size_t count) {
    ReliabilityPlot p;
    p.title = title;
    for (std::size_t i = first; i < first + count; ++i) {
      const std::string label = rows[i].mapping.substr(0, rows[i].mapping.find(" ("));
      p.series.push_back({label, reliability_bins(rows[i].pooled.probabilities, rows[i].pooled.labels, 10)});
    }
    write_reliability_plot(out_dir / png, p);
    report.image(png, title);
  };
  plot("reliability_fusion_laser.png", "P_laser before and after Platt (all scenarios)", 0, 2);
  plot("reliability_fusion_camera_fixed.png", "P_camera, fixed-size projection (all scenarios)", 2, 3);
  plot("reliability_fusion_camera_adaptive.png", "P_camera, adaptive projection (all scenarios)", 5, 3);
}

LabelledProbabilities probabilities_of(std::span<const FusionSample> samples, config::RoiMethod method,
                                       const auto& include, const laser::PlattParams& platt) {
  LabelledProbabilities out;
  for (const FusionSample& s : samples) {
    const CameraOpinion& o = s.opinion(method);
    if (!o.seen() || !include(s)) continue;
    out.probabilities.push_back(platt.probability(o.svm_score));
    out.labels.push_back(s.label);
  }
  return out;
}

}  // namespace

void LabelledProbabilities::append(const LabelledProbabilities& other) {
  probabilities.insert(probabilities.end(), other.probabilities.begin(), other.probabilities.end());
  labels.insert(labels.end(), other.labels.begin(), other.labels.end());
}

LabelledProbabilities camera_probabilities(std::span<const FusionSample> samples, config::RoiMethod method,
                                           const laser::PlattParams& platt) {
  return probabilities_of(
      samples, method, [](const FusionSample&) { return true; }, platt);
}

LabelledProbabilities refitted_camera_probabilities(std::span<const FusionSample> samples,
                                                    config::RoiMethod method) {
  std::uint32_t last_scan = 0;
  for (const FusionSample& s : samples) last_scan = std::max(last_scan, s.scan);
  const std::uint32_t half = last_scan / 2 + 1;  // scans [0, half) and [half, last]
  LabelledProbabilities out;
  for (const bool first_half : {true, false}) {
    const auto in_fold = [&](const FusionSample& s) { return (s.scan < half) == first_half; };
    // Fit on the other half.
    std::vector<double> scores;
    std::vector<int> labels;
    for (const FusionSample& s : samples) {
      if (in_fold(s) || !s.opinion(method).seen()) continue;
      scores.push_back(s.opinion(method).svm_score);
      labels.push_back(s.label);
    }
    if (!has_both_classes(labels)) {
      throw std::invalid_argument(fmt::format(
          "refitting the SVM sigmoid ({}): a half of the scans lacks a class", method_name(method)));
    }
    out.append(probabilities_of(samples, method, in_fold, laser::fit_platt(scores, labels)));
  }
  return out;
}

LabelledProbabilities laser_probabilities(std::span<const FusionSample> samples,
                                          const laser::PlattParams& platt) {
  LabelledProbabilities out;
  for (const FusionSample& s : samples) {
    out.probabilities.push_back(platt.probability(s.laser_score));
    out.labels.push_back(s.label);
  }
  return out;
}

void add_fusion_evaluation(Report& report, const std::filesystem::path& out_dir,
                           const FusionEvaluationPlan& plan, const ProgressFn& progress) {
  if (plan.runs.empty()) return;
  std::filesystem::create_directories(out_dir);
  std::vector<FusionDataset> data;
  for (const FusionRun& run : plan.runs) {
    if (progress) progress("fusion data set " + run.describe());
    data.push_back(build_fusion_dataset(run, plan.setup, progress));
  }
  report.heading(2, "Tables 7 and 8: laser and camera fused (simulated)");
  report.paragraph(fmt::format(
      "Tables (a) and (b) count the clusters the camera saw with that method (a P_camera exists); the "
      "other clusters keep P_laser and appear only in the whole-scan table. A cluster is human at "
      "probability >= {:.2f} for every detector. Frames {} x {} px, vision model A = {:.3f}, B = {:.3f}, "
      "p = {:.4f}; laser model Platt A = {:.3f}, B = {:.3f}.",
      plan.threshold, plan.setup.frame_size.width, plan.setup.frame_size.height, plan.setup.svm.platt.a,
      plan.setup.svm.platt.b, plan.setup.svm.true_negative_rate, plan.setup.laser_model->platt().a,
      plan.setup.laser_model->platt().b));
  for (const FusionDataset& d : data) add_scenario(report, out_dir, d, plan.threshold);
  add_calibration(report, out_dir, data, plan.setup);
}

}  // namespace ugvwatch::evaluation
