#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "random.hpp"
#include "ugvwatch/laser/training.hpp"

using namespace ugvwatch::laser;
using Catch::Matchers::Contains;

namespace {

// Two overlapping Gaussian classes in 13 dimensions (the basis set's width), separated along
// feature 3 only.
struct TrainingData {
  FeatureMatrix x{13};
  std::vector<int> y;
};
TrainingData gaussian_classes(std::size_t n, std::uint64_t seed, double separation) {
  ugvwatch::laser::testing::Random rng(seed);
  TrainingData d;
  std::vector<double> row(13);
  for (std::size_t i = 0; i < n; ++i) {
    const bool positive = rng.uniform() < 0.3;
    for (double& v : row) v = rng.normal();
    if (positive) row[3] += separation;
    d.x.append_row(row);
    d.y.push_back(positive ? 1 : -1);
  }
  return d;
}

}  // namespace

TEST_CASE("laser: confusion counts and the ratios derived from them", "[laser][training]") {
  const ConfusionCounts c{8, 2, 85, 5};
  CHECK(c.total() == 100);
  CHECK(c.precision() == Approx(0.8));
  CHECK(c.recall() == Approx(8.0 / 13.0));
  CHECK(c.specificity() == Approx(85.0 / 87.0));
  CHECK(c.f1() == Approx(2.0 * 0.8 * (8.0 / 13.0) / (0.8 + 8.0 / 13.0)));
  CHECK(c.accuracy() == Approx(0.93));
  const ConfusionCounts none{};
  CHECK(none.precision() == 0.0);
  CHECK(none.f1() == 0.0);

  const std::vector<double> scores{0.5, -0.1, 0.0, 2.0, -3.0};
  const std::vector<int> labels{1, 1, -1, -1, -1};
  CHECK(count_confusion(scores, labels) == ConfusionCounts{1, 1, 2, 1});  // 0.0 is not > 0
}

TEST_CASE("laser: stratified folds split every class evenly", "[laser][training]") {
  std::vector<int> labels;
  for (int i = 0; i < 101; ++i) labels.push_back(i % 7 == 0 ? 1 : -1);  // 15 positives, 86 negatives
  for (std::size_t k : {2u, 3u, 5u}) {
    const auto fold = stratified_folds(labels, k, 42);
    for (int cls : {1, -1}) {
      std::vector<std::size_t> per_fold(k, 0);
      for (std::size_t i = 0; i < labels.size(); ++i) {
        if (labels[i] == cls) ++per_fold[fold[i]];
      }
      INFO("folds " << k << " class " << cls);
      CHECK(*std::max_element(per_fold.begin(), per_fold.end()) -
                *std::min_element(per_fold.begin(), per_fold.end()) <=
            1);
    }
  }
  CHECK(stratified_folds(labels, 2, 1) == stratified_folds(labels, 2, 1));
  CHECK(stratified_folds(labels, 2, 1) != stratified_folds(labels, 2, 2));
}

TEST_CASE("laser: cross-validation scores every sample with a model that did not see it",
          "[laser][training]") {
  const TrainingData d = gaussian_classes(3000, 7, 4.0);
  const CrossValidationReport r = cross_validate(d.x, d.y, BoostingParams{});
  REQUIRE(r.per_fold.size() == 2);
  CHECK(r.total.total() == 3000);
  ConfusionCounts sum;
  for (const auto& f : r.per_fold) sum += f;
  CHECK(sum == r.total);
  CHECK(count_confusion(r.held_out_scores, d.y) == r.total);
  // Classes 4 standard deviations apart along one feature: the Bayes error with threshold at the
  // likelihood crossing is below 2.5 %; allow the learned threshold a few points more.
  CHECK(r.total.accuracy() > 0.95);
  CrossValidationParams bad;
  bad.folds = 1;
  CHECK_THROWS_WITH(cross_validate(d.x, d.y, BoostingParams{}, bad), Contains("folds"));
}

TEST_CASE("laser: train_model trains, then calibrates on held-out samples", "[laser][training]") {
  const TrainingData d = gaussian_classes(4000, 8, 2.0);
  TrainingParams params;
  params.feature_set = FeatureSet::basis;
  const Model m = train_model(d.x, d.y, params);
  CHECK(m.feature_set() == FeatureSet::basis);
  CHECK(m.classifier().learners().size() == 20);
  CHECK(m.platt().a < 0.0);  // higher score, higher probability
  CHECK(m.used_features().test(3));

  // On fresh data from the same distribution: (1) at the Platt optimum the mean probability equals
  // the mean target on the 1200 calibration samples, whose positive share has a standard error of
  // about 0.013, so the fresh mean probability is within 0.04 (3 standard errors) of the fresh
  // positive share; (2) the fitted sigmoid has a lower log-loss than the fixed logistic correction
  // A = -2, B = 0, which the paper (section 6.1) finds poor for trees with more than one split.
  const TrainingData fresh = gaussian_classes(20000, 9, 2.0);
  const PlattParams logistic_correction{-2.0, 0.0};
  double mean_p = 0.0, positive_share = 0.0, loss_platt = 0.0, loss_fixed = 0.0;
  const auto n = static_cast<double>(fresh.y.size());
  for (std::size_t i = 0; i < fresh.y.size(); ++i) {
    const double s = m.score(fresh.x.row(i));
    const double p = m.platt().probability(s);
    const double q = logistic_correction.probability(s);
    const bool positive = fresh.y[i] == 1;
    mean_p += p / n;
    positive_share += positive ? 1.0 / n : 0.0;
    loss_platt -= std::log(std::clamp(positive ? p : 1.0 - p, 1e-12, 1.0)) / n;
    loss_fixed -= std::log(std::clamp(positive ? q : 1.0 - q, 1e-12, 1.0)) / n;
  }
  CHECK(mean_p == Approx(positive_share).margin(0.04));
  CHECK(loss_platt < loss_fixed);

  params.feature_set = FeatureSet::proposed;
  CHECK_THROWS_WITH(train_model(d.x, d.y, params), Contains("63"));
}
