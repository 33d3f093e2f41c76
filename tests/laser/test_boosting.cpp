#include <catch2/catch.hpp>
#include <cmath>

#include "random.hpp"
#include "ugvwatch/laser/boosting.hpp"

using namespace ugvwatch::laser;
using Catch::Matchers::Contains;

namespace {

struct BoostingData {
  FeatureMatrix x{2};
  std::vector<int> y;
};

// Uniform points in the unit square labelled by `rule`.
template <typename Rule>
BoostingData make_data(std::size_t n, std::uint64_t seed, Rule rule) {
  ugvwatch::laser::testing::Random rng(seed);
  BoostingData d;
  for (std::size_t i = 0; i < n; ++i) {
    const double row[2] = {rng.uniform(), rng.uniform()};
    d.x.append_row(row);
    d.y.push_back(rule(row[0], row[1]) ? 1 : -1);
  }
  return d;
}

double accuracy(const BoostedClassifier& h, const BoostingData& d) {
  std::size_t right = 0;
  for (std::size_t i = 0; i < d.y.size(); ++i) right += ((h.score(d.x.row(i)) > 0.0) == (d.y[i] == 1));
  return static_cast<double>(right) / static_cast<double>(d.y.size());
}

}  // namespace

TEST_CASE("laser: Real AdaBoost separates a problem with a margin perfectly", "[laser][boosting]") {
  // Positives have x0 >= 0.6, negatives x0 <= 0.4; x1 is noise.
  const auto keep_margin = [](BoostingData d) {
    BoostingData out;
    for (std::size_t i = 0; i < d.y.size(); ++i) {
      const double x0 = d.x(i, 0);
      if (x0 > 0.4 && x0 < 0.6) continue;
      out.x.append_row(d.x.row(i));
      out.y.push_back(x0 >= 0.6 ? 1 : -1);
    }
    return out;
  };
  const BoostingData train = keep_margin(make_data(2000, 1, [](double, double) { return false; }));
  const BoostingData test = keep_margin(make_data(2000, 2, [](double, double) { return false; }));
  const BoostedClassifier h = train_real_adaboost(train.x, train.y);
  CHECK(h.learners().size() == 20);
  CHECK(accuracy(h, train) == 1.0);
  CHECK(accuracy(h, test) == 1.0);  // any threshold inside the margin separates unseen data too
  const TreeNode& root = h.learners().front().nodes().front();
  CHECK(root.feature == 0);
  CHECK(root.threshold > 0.4);
  CHECK(root.threshold < 0.6);
  // The leaves give half the log-odds: on separable data the strong score grows with the margin.
  CHECK(h.score(std::vector<double>{0.9, 0.5}) > 0.0);
  CHECK(h.score(std::vector<double>{0.1, 0.5}) < 0.0);
}

TEST_CASE("laser: two-split trees learn an XOR that stumps cannot", "[laser][boosting]") {
  // Positive iff exactly one coordinate exceeds 0.4: quadrant masses 0.16 (-), 0.24 (+), 0.24 (+),
  // 0.36 (-). Stumps sum to an additive f(x0) + g(x1); for any rectangle with one corner in each
  // quadrant the two positive corners and the two negative ones have the same sum, so one corner is
  // always wrong. With the corners uniform in their quadrants, the four per-quadrant error rates
  // add up to at least 1, so the error is at least the smallest quadrant mass: accuracy <= 0.84.
  const auto xor_rule = [](double a, double b) { return (a > 0.4) != (b > 0.4); };
  const BoostingData train = make_data(4000, 3, xor_rule);
  const BoostingData test = make_data(10000, 4, xor_rule);

  BoostingParams stumps;
  stumps.splits_per_learner = 1;
  const BoostedClassifier h_stumps = train_real_adaboost(train.x, train.y, stumps);
  for (const auto& learner : h_stumps.learners()) CHECK(learner.split_count() <= 1);
  // 0.84 plus four standard errors of a 10000-sample accuracy (sd <= 0.005).
  CHECK(accuracy(h_stumps, test) < 0.86);

  const BoostedClassifier h_trees = train_real_adaboost(train.x, train.y);  // 2 splits, 20 rounds
  for (const auto& learner : h_trees.learners()) CHECK(learner.split_count() <= 2);
  // Two 3-leaf trees represent this XOR exactly, so only the estimated thresholds limit accuracy.
  CHECK(accuracy(h_trees, test) > 0.97);
}

TEST_CASE("laser: weak learners read only the features they split on", "[laser][boosting]") {
  ugvwatch::laser::testing::Random rng(5);
  FeatureMatrix x(4);
  std::vector<int> y;
  for (int i = 0; i < 500; ++i) {
    const double row[4] = {rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform()};
    x.append_row(row);
    y.push_back(row[2] > 0.5 ? 1 : -1);  // only feature 2 matters
  }
  BoostingParams p;
  p.rounds = 3;
  p.splits_per_learner = 1;
  const BoostedClassifier h = train_real_adaboost(x, y, p);
  // The first stump separates perfectly, which scales every weight of a class alike, so every
  // round sees the same weighted problem and picks the same feature.
  CHECK(h.used_features().indices() == std::vector<std::size_t>{2});
  // A score reads only used features: NaN elsewhere changes nothing.
  CHECK(h.score(std::vector<double>{std::nan(""), std::nan(""), 0.8, std::nan("")}) ==
        h.score(std::vector<double>{0.0, 0.0, 0.8, 0.0}));
  CHECK(h.score(std::vector<double>{0.0, 0.0, 0.8, 0.0}) > 0.0);
}

TEST_CASE("laser: a weak learner must be a tree", "[laser][boosting]") {
  CHECK_NOTHROW(
      WeakLearner({TreeNode{0, 0.5, 1, 2, 0}, TreeNode{-1, 0, -1, -1, -1.0}, TreeNode{-1, 0, -1, -1, 1.0}}));
  CHECK_THROWS_WITH(WeakLearner({TreeNode{0, 0.5, 1, 1, 0}, TreeNode{-1, 0, -1, -1, 1.0}}),
                    Contains("reached 2 times"));
  CHECK_THROWS_WITH(WeakLearner({TreeNode{0, 0.5, 0, 1, 0}, TreeNode{}}), Contains("must come after"));
  CHECK_THROWS_WITH(WeakLearner({TreeNode{-1, 0, -1, -1, INFINITY}}), Contains("not finite"));
  // Equal trees compare equal whatever node order they were given in.
  const WeakLearner breadth({TreeNode{0, 0.5, 1, 2, 0}, TreeNode{1, 0.2, 3, 4, 0},
                             TreeNode{-1, 0, -1, -1, 3.0}, TreeNode{-1, 0, -1, -1, 1.0},
                             TreeNode{-1, 0, -1, -1, 2.0}});
  const WeakLearner depth({TreeNode{0, 0.5, 1, 4, 0}, TreeNode{1, 0.2, 2, 3, 0}, TreeNode{-1, 0, -1, -1, 1.0},
                           TreeNode{-1, 0, -1, -1, 2.0}, TreeNode{-1, 0, -1, -1, 3.0}});
  CHECK(breadth == depth);
  CHECK(breadth.evaluate(std::vector<double>{0.4, 0.3}) == 2.0);
}

TEST_CASE("laser: bad training data is an error naming the problem", "[laser][boosting]") {
  FeatureMatrix x(1);
  for (double v : {0.1, 0.2, 0.3}) x.append_row(std::vector<double>{v});
  CHECK_THROWS_WITH(train_real_adaboost(x, std::vector<int>{1, -1}), Contains("3 samples but 2 labels"));
  CHECK_THROWS_WITH(train_real_adaboost(x, std::vector<int>{1, 0, -1}), Contains("label of sample 1"));
  CHECK_THROWS_WITH(train_real_adaboost(x, std::vector<int>{1, 1, 1}), Contains("no negative"));
  x(2, 0) = std::nan("");
  CHECK_THROWS_WITH(train_real_adaboost(x, std::vector<int>{1, -1, 1}), Contains("feature 0 of sample 2"));
  BoostingParams p;
  p.rounds = 0;
  CHECK_THROWS_WITH(validate(p), Contains("rounds"));
  p = {};
  p.splits_per_learner = 0;
  CHECK_THROWS_WITH(validate(p), Contains("splits_per_learner"));
}

TEST_CASE("laser: the laid-out forest scores exactly as its trees do, one row or a scan's rows at once",
          "[laser][boosting]") {
  // Deep, lopsided trees (best-first growth at 16 splits), trained on a rule with structure.
  const auto d =
      make_data(600, 11, [](double a, double b) { return std::sin(9 * a) * std::cos(7 * b) > 0.1; });
  BoostingParams params;
  params.rounds = 40;
  params.splits_per_learner = 16;
  const auto h = train_real_adaboost(d.x, d.y, params);
  REQUIRE(h.learners().size() == 40);

  ugvwatch::laser::testing::Random rng(5);
  std::vector<double> rows;
  constexpr std::size_t kRows = 37;
  for (std::size_t i = 0; i < 2 * kRows; ++i) rows.push_back(rng.uniform(-0.2, 1.2));
  std::vector<double> batch(kRows, -1.0);
  h.score_rows(rows, 2, kRows, batch);
  for (std::size_t r = 0; r < kRows; ++r) {
    const std::span<const double> x(rows.data() + 2 * r, 2);
    double by_trees = 0.0;  // the trees themselves, in the learners' order
    for (const auto& learner : h.learners()) by_trees += learner.evaluate(x);
    INFO("row " << r);
    CHECK(h.score(x) == by_trees);  // the same bits, not only close
    CHECK(batch[r] == by_trees);
  }
  // A copy scores alike, and equality is the trees'.
  const BoostedClassifier copy = h;
  CHECK(copy == h);
  CHECK(copy.score(std::span<const double>(rows.data(), 2)) ==
        h.score(std::span<const double>(rows.data(), 2)));
}
