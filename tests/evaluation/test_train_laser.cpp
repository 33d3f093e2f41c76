#include <catch2/catch.hpp>
#include <filesystem>

#include "support/temp_dir.hpp"
#include "ugvwatch/evaluation/laser_training.hpp"
#include "ugvwatch/evaluation/training_scenes.hpp"
#include "ugvwatch/laser/model_io.hpp"

using ugvwatch::testing::TempDir;

namespace ev = ugvwatch::evaluation;
namespace laser = ugvwatch::laser;

TEST_CASE("train-laser: a tiny run writes a model that loads and scores", "[evaluation][train]") {
  const TempDir dir;
  ev::LaserTrainingPlan plan;
  plan.runs = {{"walls_and_cylinders", 5, 40, 4, {}}, {"cluttered_room", 2, 20, 8, {}}};
  plan.runs[1].variation.self_hits = true;
  plan.boosting.rounds = 5;
  const ev::LaserTrainingResult result = ev::train_laser(plan);
  CHECK(result.data.scans() == 60);
  CHECK(result.data.positives() > 0);
  REQUIRE(result.comparison.results.size() == 3);
  for (const auto& r : result.comparison.results) CHECK(r.counts.total() == result.data.size());

  const auto path = dir.path() / "model.txt";
  laser::save_model(path, result.model);
  const laser::Model loaded = laser::load_model(path);
  CHECK(loaded == result.model);
  CHECK(loaded.classifier().learners().size() == 5);
  // The model separates the classes it was trained on better than chance.
  const laser::FeatureMatrix x = result.data.features(loaded.feature_set());
  std::size_t right = 0;
  for (std::size_t i = 0; i < x.rows(); ++i)
    right += (loaded.score(x.row(i)) > 0) == (result.data.labels()[i] > 0);
  CHECK(right * 2 > x.rows());

  // Same plan, same model.
  CHECK(ev::train_laser(plan).model == result.model);
}

TEST_CASE("train-laser: a proposed_context model round-trips through its file", "[evaluation][train]") {
  const TempDir dir;
  ev::LaserTrainingPlan plan;
  plan.runs = {{"walls_and_cylinders", 5, 30, 4, {}}};
  plan.boosting.rounds = 8;
  plan.compare_feature_sets = false;
  plan.feature_set = laser::FeatureSet::proposed_context;
  const ev::LaserTrainingResult result = ev::train_laser(plan);
  CHECK(result.model.feature_set() == laser::FeatureSet::proposed_context);
  const auto path = dir.path() / "model.txt";
  laser::save_model(path, result.model);
  const laser::Model loaded = laser::load_model(path);
  CHECK(loaded == result.model);
  const laser::FeatureMatrix x = result.data.features(loaded.feature_set());
  REQUIRE(x.cols() == 65);
  std::size_t right = 0;
  for (std::size_t i = 0; i < x.rows(); ++i)
    right += (loaded.score(x.row(i)) > 0) == (result.data.labels()[i] > 0);
  CHECK(right * 2 > x.rows());
}

TEST_CASE("train-laser: bad plans are named errors", "[evaluation][train]") {
  ev::LaserTrainingPlan plan;
  CHECK_THROWS_WITH(ev::train_laser(plan), Catch::Contains("nothing to train on"));
  plan.runs = {{"no_such_scene", 1, 1, 1, {}}};
  CHECK_THROWS_WITH(ev::train_laser(plan), Catch::Contains("unknown scene 'no_such_scene'"));
  plan.runs = {{"gym_static", 1, 0, 1, {}}};
  CHECK_THROWS_WITH(ev::train_laser(plan), Catch::Contains("scans and stride must be > 0"));
}

TEST_CASE("train-laser: the cluttered room is seeded", "[evaluation][train]") {
  const auto a = ev::cluttered_room(3);
  const auto b = ev::cluttered_room(3);
  const auto c = ev::cluttered_room(4);
  CHECK(a.world.primitives().size() == b.world.primitives().size());
  CHECK(a.people.size() == b.people.size());
  CHECK(a.world.primitives().size() > 10);
  CHECK((a.world.primitives().size() != c.world.primitives().size() || a.people.size() != c.people.size()));
}
