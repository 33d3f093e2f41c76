#include <catch2/catch.hpp>
#include <cmath>

#include "random.hpp"
#include "ugvwatch/laser/calibration.hpp"

using namespace ugvwatch::laser;
using Catch::Matchers::Contains;

TEST_CASE("laser: Platt scaling recovers the sigmoid the labels were drawn from", "[laser][calibration]") {
  // 50000 scores uniform in [-4, 4]; the maximum-likelihood estimates then have standard errors of
  // about 0.013 (A) and 0.016 (B) (inverse Fisher information), so 0.07 is about five of them.
  for (const auto& [a, b] : {std::pair{-1.5, 0.4}, std::pair{-2.0, 0.0}, std::pair{-0.7, -1.0}}) {
    ugvwatch::laser::testing::Random rng(11);
    std::vector<double> scores;
    std::vector<int> labels;
    for (int i = 0; i < 50000; ++i) {
      const double s = rng.uniform(-4.0, 4.0);
      scores.push_back(s);
      labels.push_back(rng.bernoulli(1.0 / (1.0 + std::exp(a * s + b))) ? 1 : -1);
    }
    const PlattParams fit = fit_platt(scores, labels);
    INFO("true A " << a << " B " << b << ", fitted A " << fit.a << " B " << fit.b);
    CHECK(fit.a == Approx(a).margin(0.07));
    CHECK(fit.b == Approx(b).margin(0.07));
  }
}

TEST_CASE("laser: the Platt fit is a stationary point of the regularised likelihood",
          "[laser][calibration]") {
  const std::vector<double> scores{-3.0, -1.0, -0.5, 0.2, 0.4, 1.0, 2.5, -2.0, 0.1, 1.5};
  const std::vector<int> labels{-1, -1, 1, -1, 1, 1, 1, -1, -1, 1};
  const PlattParams fit = fit_platt(scores, labels);
  // Targets (N+ + 1)/(N+ + 2) and 1/(N- + 2) with N+ = N- = 5; the gradient of the negative
  // log-likelihood is sum (t - p) (s, 1).
  double ga = 0.0, gb = 0.0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const double t = labels[i] == 1 ? 6.0 / 7.0 : 1.0 / 7.0;
    const double p = 1.0 / (1.0 + std::exp(fit.a * scores[i] + fit.b));
    ga += (t - p) * scores[i];
    gb += t - p;
  }
  CHECK(ga == Approx(0.0).margin(1e-5));
  CHECK(gb == Approx(0.0).margin(1e-5));
  CHECK(fit.probability(2.0) > fit.probability(-2.0));
}

TEST_CASE("laser: separable calibration data still gives a finite sigmoid", "[laser][calibration]") {
  const std::vector<double> scores{-3.0, -2.0, -1.0, 1.0, 2.0, 3.0};
  const std::vector<int> labels{-1, -1, -1, 1, 1, 1};
  const PlattParams fit = fit_platt(scores, labels);
  CHECK(std::isfinite(fit.a));
  CHECK(fit.a < 0.0);
  // An unregularised fit would run to A = -infinity and probability 1 at s = 3. At the optimum the
  // derivative in B vanishes: the mean probability equals the mean target, (3 * 4/5 + 3 * 1/5) / 6.
  CHECK(fit.probability(3.0) < 0.95);
  double mean = 0.0;
  for (double s : scores) mean += fit.probability(s) / 6.0;
  CHECK(mean == Approx(0.5).margin(1e-6));
}

TEST_CASE("laser: probabilities stay finite for extreme scores", "[laser][calibration]") {
  const PlattParams p{-2.0, 0.0};
  CHECK(p.probability(0.0) == Approx(0.5));
  CHECK(p.probability(1e6) == 1.0);
  CHECK(p.probability(-1e6) == 0.0);
  CHECK(p.probability(1.0) == Approx(1.0 / (1.0 + std::exp(-2.0))));
}

TEST_CASE("laser: bad calibration input is an error naming the problem", "[laser][calibration]") {
  CHECK_THROWS_WITH(fit_platt(std::vector<double>{1.0}, std::vector<int>{}),
                    Contains("1 scores but 0 labels"));
  CHECK_THROWS_WITH(fit_platt(std::vector<double>{1.0, 2.0}, std::vector<int>{1, 1}),
                    Contains("no negative"));
  CHECK_THROWS_WITH(fit_platt(std::vector<double>{1.0, 2.0}, std::vector<int>{1, 2}), Contains("label 1"));
  CHECK_THROWS_WITH(fit_platt(std::vector<double>{1.0, NAN}, std::vector<int>{1, -1}), Contains("score 1"));
}
