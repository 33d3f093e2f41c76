#include <catch2/catch.hpp>

#include "ugvwatch/evaluation/laser_dataset.hpp"
#include "ugvwatch/laser/features.hpp"

namespace ev = ugvwatch::evaluation;
namespace laser = ugvwatch::laser;

TEST_CASE("dataset: a few scans of walls_and_cylinders give both classes", "[evaluation][dataset]") {
  const std::vector<ev::ScenarioRun> runs{{"walls_and_cylinders", 3, 20, 4, {}}};
  const ev::LaserDataset data = ev::build_simulated_dataset(runs, laser::SegmentationParams{});
  CHECK(data.scans() == 20);
  REQUIRE(data.size() > 0);
  CHECK(data.positives() > 0);
  CHECK(data.positives() < data.size());
  for (const auto& o : data.origins()) {
    CHECK(o.run == 0);
    CHECK(o.scan < 20);
  }

  // Each sample keeps its context in its scan; proposed_context is proposed and then that context.
  const auto proposed = data.features(laser::FeatureSet::proposed);
  const auto with_context = data.features(laser::FeatureSet::proposed_context);
  REQUIRE(with_context.cols() == 65);
  bool some_neighbour = false;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const auto& c = data.context(i);
    CHECK(c.free_margin_m >= -laser::kMaxFreeMarginM);
    CHECK(c.free_margin_m <= laser::kMaxFreeMarginM);
    CHECK(c.nearest_cluster_m > 0.0);
    CHECK(c.nearest_cluster_m <= laser::kMaxNearestClusterM);
    some_neighbour = some_neighbour || c.nearest_cluster_m < laser::kMaxNearestClusterM;
    for (std::size_t k = 0; k < 63; ++k) REQUIRE(with_context.row(i)[k] == proposed.row(i)[k]);
    CHECK(with_context.row(i)[63] == c.free_margin_m);
    CHECK(with_context.row(i)[64] == c.nearest_cluster_m);
  }
  CHECK(some_neighbour);

  // Appending keeps each sample's context with it.
  ev::LaserDataset twice = data;
  twice.append(data, 1);
  REQUIRE(twice.size() == 2 * data.size());
  CHECK(twice.context(data.size()) == data.context(0));
}
