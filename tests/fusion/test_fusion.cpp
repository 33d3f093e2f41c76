#include <catch2/catch.hpp>

#include "ugvwatch/fusion/fusion.hpp"

using ugvwatch::fusion::FusionRule;
using ugvwatch::fusion::fuse;

TEST_CASE("fusion: the three rules on hand-computed values", "[fusion]") {
  CHECK(fuse(FusionRule::max, 0.81, 0.93) == Approx(0.93));
  CHECK(fuse(FusionRule::mean, 0.81, 0.93) == Approx(0.87));
  // 0.81*0.93 / (0.81*0.93 + 0.19*0.07) = 0.7533 / 0.7666
  CHECK(fuse(FusionRule::bayes, 0.81, 0.93) == Approx(0.7533 / 0.7666));
  // Two weak opinions reinforce each other under Bayes but not under the mean.
  CHECK(fuse(FusionRule::bayes, 0.7, 0.7) == Approx(0.49 / (0.49 + 0.09)));
  CHECK(fuse(FusionRule::mean, 0.7, 0.7) == Approx(0.7));
}

TEST_CASE("fusion: a cluster the camera did not see keeps the laser probability", "[fusion]") {
  for (const auto rule : {FusionRule::max, FusionRule::mean, FusionRule::bayes}) {
    CHECK(fuse(rule, 0.42, std::nullopt) == Approx(0.42));
  }
}

TEST_CASE("fusion: Bayes with a neutral camera is the laser alone, opposite certainties are neutral", "[fusion]") {
  CHECK(fuse(FusionRule::bayes, 0.3, 0.5) == Approx(0.3));
  CHECK(fuse(FusionRule::bayes, 1.0, 0.0) == Approx(0.5));
  CHECK(fuse(FusionRule::bayes, 1.0, 0.2) == Approx(1.0));
}
