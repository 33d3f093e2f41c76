// The counting rules of Tables 7 and 8 on hand-made clusters whose counts were worked out by hand.
#include <catch2/catch.hpp>
#include <optional>
#include <stdexcept>

#include "ugvwatch/evaluation/fusion_evaluation.hpp"
#include "ugvwatch/evaluation/fusion_report.hpp"

namespace ev = ugvwatch::evaluation;
using ugvwatch::config::RoiMethod;
using ugvwatch::evaluation::FusionDetector;

namespace {

ev::CameraOpinion seen(double p_camera) {
  ev::CameraOpinion o;
  o.visibility = ugvwatch::vision::Visibility::seen;
  o.p_camera = p_camera;
  return o;
}

ev::CameraOpinion unseen() {
  ev::CameraOpinion o;
  o.visibility = ugvwatch::vision::Visibility::outside_image;
  return o;
}

ev::FusionSample sample(int label, double p_laser, ev::CameraOpinion adaptive,
                        ev::CameraOpinion fixed = unseen()) {
  ev::FusionSample s;
  s.label = label;
  s.p_laser = p_laser;
  s.adaptive = adaptive;
  s.fixed = fixed;
  return s;
}

// Per cluster, with the threshold 0.5 (at or above: human):
//        label  P_laser P_camera | laser camera max   mean         Bayes
//  s1    +1     0.8     0.9      | TP    TP     TP    0.85 TP      0.973 TP
//  s2    +1     0.3     0.8      | FN    TP     TP    0.55 TP      0.632 TP
//  s3    +1     0.6     0.2      | TP    FN     TP    0.40 FN      0.273 FN
//  s4    -1     0.7     0.1      | FP    TN     FP    0.40 TN      0.206 TN
//  s5    -1     0.2     0.6      | TN    FP     FP    0.40 TN      0.273 TN
//  s6    -1     0.75    0.25     | FP    TN     FP    0.50 FP      0.500 FP   (exactly at the threshold)
//  s7    +1     0.9     unseen   | whole scan only: P_laser under every rule, TP
//  s8    -1     0.6     unseen   | whole scan only: FP
//  s9    -1     0.1     unseen by the adaptive method (whole scan: TN); the fixed method saw it, 0.8
std::vector<ev::FusionSample> hand_made() {
  return {sample(1, 0.8, seen(0.9)),  sample(1, 0.3, seen(0.8)),  sample(1, 0.6, seen(0.2)),
          sample(-1, 0.7, seen(0.1)), sample(-1, 0.2, seen(0.6)), sample(-1, 0.75, seen(0.25)),
          sample(1, 0.9, unseen()),   sample(-1, 0.6, unseen()),  sample(-1, 0.1, unseen(), seen(0.8))};
}

ev::ConfusionCounts counts(std::size_t tp, std::size_t fp, std::size_t tn, std::size_t fn) {
  ev::ConfusionCounts c;
  c.true_positives = tp;
  c.false_positives = fp;
  c.true_negatives = tn;
  c.false_negatives = fn;
  return c;
}

}  // namespace

TEST_CASE("fusion counting: Tables 7 and 8 count the clusters the camera saw", "[evaluation][fusion]") {
  const auto data = hand_made();
  const ev::FusionEvaluation e = ev::evaluate_fusion(data, RoiMethod::adaptive, 0.5);
  CHECK(e.clusters == 9);
  CHECK(e.humans == 4);
  CHECK(e.seen == 6);
  CHECK(e.seen_humans == 3);
  CHECK(e.seen_labels == std::vector<int>{1, 1, 1, -1, -1, -1});
  CHECK(e.counts(FusionDetector::laser) == counts(2, 2, 1, 1));
  CHECK(e.counts(FusionDetector::camera) == counts(2, 1, 2, 1));
  CHECK(e.counts(FusionDetector::maximum) == counts(3, 3, 0, 0));
  CHECK(e.counts(FusionDetector::mean) == counts(2, 1, 2, 1));
  CHECK(e.counts(FusionDetector::bayes) == counts(2, 1, 2, 1));
  CHECK(e.seen_probabilities[static_cast<std::size_t>(FusionDetector::mean)] ==
        std::vector<double>{(0.8 + 0.9) / 2, (0.3 + 0.8) / 2, (0.6 + 0.2) / 2, (0.7 + 0.1) / 2,
                            (0.2 + 0.6) / 2, 0.5});
}

TEST_CASE("fusion counting: unseen clusters keep P_laser in the whole-scan counts", "[evaluation][fusion]") {
  const auto data = hand_made();
  const ev::FusionEvaluation e = ev::evaluate_fusion(data, RoiMethod::adaptive, 0.5);
  const auto all = [&](FusionDetector d) { return e.all_counts[static_cast<std::size_t>(d)]; };
  CHECK(all(FusionDetector::laser) == counts(3, 3, 2, 1));
  CHECK(all(FusionDetector::camera) == counts(2, 1, 2, 1));  // the camera alone has the seen ones only
  CHECK(all(FusionDetector::maximum) == counts(4, 4, 1, 0));
  CHECK(all(FusionDetector::mean) == counts(3, 2, 3, 1));
  CHECK(all(FusionDetector::bayes) == counts(3, 2, 3, 1));
}

TEST_CASE("fusion counting: each method counts its own seen clusters", "[evaluation][fusion]") {
  const auto data = hand_made();
  const ev::FusionEvaluation e = ev::evaluate_fusion(data, RoiMethod::fixed, 0.5);
  CHECK(e.seen == 1);
  CHECK(e.seen_humans == 0);
  // s9: P_laser 0.1, P_camera 0.8: laser TN, camera FP, max FP, mean 0.45 TN, Bayes 0.31 TN.
  CHECK(e.counts(FusionDetector::laser) == counts(0, 0, 1, 0));
  CHECK(e.counts(FusionDetector::camera) == counts(0, 1, 0, 0));
  CHECK(e.counts(FusionDetector::maximum) == counts(0, 1, 0, 0));
  CHECK(e.counts(FusionDetector::mean) == counts(0, 0, 1, 0));
  CHECK(e.counts(FusionDetector::bayes) == counts(0, 0, 1, 0));
}

TEST_CASE("fusion counting: another threshold moves the counts", "[evaluation][fusion]") {
  const auto data = hand_made();
  // At 0.7: laser s1 TP, s4 FP (0.7 is at the threshold), s6 FP; camera s1, s2 TP; mean 0.85 only (s1)
  // TP; Bayes s1 (0.973) TP; max s1, s2 TP, s4, s6 FP.
  const ev::FusionEvaluation e = ev::evaluate_fusion(data, RoiMethod::adaptive, 0.7);
  CHECK(e.counts(FusionDetector::laser) == counts(1, 2, 1, 2));
  CHECK(e.counts(FusionDetector::camera) == counts(2, 0, 3, 1));
  CHECK(e.counts(FusionDetector::mean) == counts(1, 0, 3, 2));
  CHECK(e.counts(FusionDetector::bayes) == counts(1, 0, 3, 2));
  CHECK(e.counts(FusionDetector::maximum) == counts(2, 2, 1, 1));  // s3: max 0.6 is below 0.7
}

TEST_CASE("fusion counting: bad input is refused with a reason", "[evaluation][fusion]") {
  CHECK_THROWS_AS(ev::detector_probability(FusionDetector::camera, 0.4, std::nullopt), std::invalid_argument);
  CHECK(ev::detector_probability(FusionDetector::bayes, 0.4, std::nullopt) == 0.4);
  auto data = hand_made();
  CHECK_THROWS_AS(ev::evaluate_fusion(data, RoiMethod::adaptive, 1.5), std::invalid_argument);
  data[2].label = 0;
  CHECK_THROWS_WITH(ev::evaluate_fusion(data, RoiMethod::adaptive, 0.5), Catch::Contains("sample 2"));
}

TEST_CASE("fusion table: ours beside the paper's Table 7(b), counts included", "[evaluation][fusion]") {
  const auto data = hand_made();
  const ev::FusionEvaluation e = ev::evaluate_fusion(data, RoiMethod::adaptive, 0.5);
  const ev::Table t = ev::fusion_table("t", "title", e, ugvwatch::sim::ScenarioKind::gym_moving);
  REQUIRE(t.columns == std::vector<std::string>{"detector", "precision", "paper", "recall", "paper",
                                                "specificity", "paper", "F1", "paper", "TP", "FP", "TN",
                                                "FN"});
  REQUIRE(t.rows.size() == 5);
  // Laser: precision 2/4, recall 2/3, specificity 1/3, F1 2·0.5·0.667/1.167 = 4/7; the paper's
  // Table 7(b) laser column 98.44 %, 90.72 %, 97.12 %.
  CHECK(t.rows[0] == std::vector<std::string>{"Laser", "50.00%", "98.44%", "66.67%", "90.72%", "33.33%",
                                              "97.12%", "57.14%", "94.42%*", "2", "2", "1", "1"});
  CHECK(t.rows[4][0] == "Bayes");
  CHECK(t.rows[4][2] == "99.88%");
  // The static gym has no fusion table in the paper: our columns only.
  const ev::Table plain = ev::fusion_table("p", "title", e, ugvwatch::sim::ScenarioKind::gym_static);
  CHECK(plain.columns.size() == 9);
}

TEST_CASE("fusion: the paper's Tables 7, 8 and 4 as printed", "[evaluation][fusion]") {
  using ugvwatch::sim::ScenarioKind;
  const auto outdoor_fixed_max =
      ev::paper_fusion_result(ScenarioKind::outdoor_moving, RoiMethod::fixed, FusionDetector::maximum);
  REQUIRE(outdoor_fixed_max);
  CHECK(outdoor_fixed_max->precision == 0.8551);
  CHECK(outdoor_fixed_max->recall == 0.9117);
  CHECK(outdoor_fixed_max->specificity == 0.9518);
  const auto gym_fixed_camera =
      ev::paper_fusion_result(ScenarioKind::gym_moving, RoiMethod::fixed, FusionDetector::camera);
  REQUIRE(gym_fixed_camera);
  CHECK(gym_fixed_camera->recall == 0.9133);
  CHECK_FALSE(ev::paper_fusion_result(ScenarioKind::gym_static, RoiMethod::adaptive, FusionDetector::laser));
  CHECK(ev::paper_table4(ScenarioKind::outdoor_moving, RoiMethod::adaptive)->clusters == 30543);
  CHECK(ev::paper_table4(ScenarioKind::gym_moving, RoiMethod::fixed)->humans == 10780);
}

TEST_CASE("fusion: the score behind a Platt probability", "[evaluation][fusion]") {
  const ugvwatch::laser::PlattParams platt{-3.057205, -4.186536};
  for (const double score : {-6.0, -1.37, 0.0, 0.5, 3.0}) {
    CHECK(ev::score_from_probability(platt, platt.probability(score)) == Approx(score).margin(1e-9));
  }
  // Saturated at 1: the score where the sigmoid reaches 1 in double precision.
  const double top = ev::score_from_probability(platt, 1.0);
  CHECK(platt.probability(top) == 1.0);
  CHECK_THROWS_AS(ev::score_from_probability(platt, 1.5), std::invalid_argument);
  CHECK_THROWS_AS(ev::score_from_probability({0.0, 1.0}, 0.5), std::invalid_argument);
}

TEST_CASE("fusion calibration: the uncalibrated and the refitted mappings", "[evaluation][fusion]") {
  std::vector<ev::FusionSample> data;
  // Scores -2..2 in both halves of the "run" (scans 0..9); humans where the score is positive, but
  // one exception per half so that the fit stays finite.
  for (std::uint32_t scan = 0; scan < 10; ++scan) {
    for (const double score : {-2.0, -1.0, -0.5, 0.5, 1.0, 2.0}) {
      ev::FusionSample s;
      s.scan = scan;
      s.label = (score > 0) != (score == 0.5 && scan % 5 == 0) ? 1 : -1;
      s.laser_score = score;
      s.adaptive.visibility = ugvwatch::vision::Visibility::seen;
      s.adaptive.p_camera = 0.5;  // not used by the mappings: they start from the score
      s.adaptive.svm_score = score;
      data.push_back(s);
    }
  }
  const ev::LabelledProbabilities plain =
      ev::camera_probabilities(data, RoiMethod::adaptive, ev::kSvmPlainSigmoid);
  REQUIRE(plain.probabilities.size() == data.size());
  CHECK(plain.probabilities[0] == Approx(1.0 / (1.0 + std::exp(2.0))));
  const ev::LabelledProbabilities laser = ev::laser_probabilities(data, ev::kLaserLogisticCorrection);
  CHECK(laser.probabilities[5] == Approx(1.0 / (1.0 + std::exp(-4.0))));
  CHECK(ev::camera_probabilities(data, RoiMethod::fixed, ev::kSvmPlainSigmoid).labels.empty());
  const ev::LabelledProbabilities refit = ev::refitted_camera_probabilities(data, RoiMethod::adaptive);
  REQUIRE(refit.probabilities.size() == data.size());
  // Both halves are alike, so both fits rank the scores the same way: higher score, higher probability.
  CHECK(refit.probabilities[5] > refit.probabilities[3]);
  CHECK(refit.probabilities[3] > refit.probabilities[0]);
  // A half with one class only cannot be refitted.
  for (auto& s : data) {
    if (s.scan >= 5) s.label = -1;
  }
  CHECK_THROWS_AS(ev::refitted_camera_probabilities(data, RoiMethod::adaptive), std::invalid_argument);
}

TEST_CASE("fusion range table: the seen clusters by range band", "[evaluation][fusion]") {
  auto data = hand_made();
  // s1, s2 (humans) and s4 (not) at 3 m; s3 (human), s5, s6 (not) at 13 m; the unseen ones at 7 m.
  for (std::size_t i = 0; i < data.size(); ++i)
    data[i].range_m = i < 6 ? (i == 0 || i == 1 || i == 3 ? 3.0 : 13.0) : 7.0;
  const ev::Table t = ev::range_table("r", "r", data);
  REQUIRE(t.rows.size() == 12);  // two methods x six bands
  // adaptive, 0-4 m: humans s1 (camera 0.9, laser 0.8), s2 (0.8, 0.3); s4 not human, camera 0.1.
  CHECK(t.rows[6] == std::vector<std::string>{"adaptive", "0-4 m", "2", "100.0%", "50.0%", "1", "0"});
  // adaptive, 6-8 m: only unseen clusters.
  CHECK(t.rows[8] == std::vector<std::string>{"adaptive", "6-8 m", "0", "n/a", "n/a", "0", "0"});
  // adaptive, >= 12.5 m: s3 (camera 0.2, laser 0.6); s5 (camera 0.6: a false positive), s6 (0.25).
  CHECK(t.rows[11] == std::vector<std::string>{"adaptive", ">= 12.5 m", "1", "0.0%", "100.0%", "2", "1"});
  // fixed: s9 alone was seen, at 7 m.
  CHECK(t.rows[2] == std::vector<std::string>{"fixed-size", "6-8 m", "0", "n/a", "n/a", "1", "1"});
}
