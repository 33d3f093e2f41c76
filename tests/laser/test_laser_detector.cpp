#include <algorithm>
#include <catch2/catch.hpp>

#include "random.hpp"
#include "scene.hpp"
#include "ugvwatch/laser/laser_detector.hpp"
#include "ugvwatch/laser/training.hpp"

using namespace ugvwatch;
using namespace ugvwatch::laser;
using namespace ugvwatch::laser::testing;

namespace {

// Training clusters from single-object scenes: people (two legs, varying gap, range, bearing) and
// things that are not people (walls, poles, boxes' corners).
Model train_on_synthetic_scenes(FeatureSet set = FeatureSet::proposed) {
  Random rng(31);
  Segmenter segmenter;
  FeatureMatrix x(feature_count(set));
  std::vector<int> y;
  const auto add_clusters = [&](const Scene& scene, int label) {
    const Scan scan = scene.cast().scan;
    const auto clusters = segmenter.segment(scan);
    const auto contexts = compute_context_features(scan, clusters);
    for (std::size_t i = 0; i < clusters.size(); ++i) {
      x.append_row(compute_features(clusters[i], contexts[i], set));
      y.push_back(label);
    }
  };
  for (int i = 0; i < 300; ++i) {
    const double range = rng.uniform(1.0, 8.0), bearing = rng.uniform(-1.5, 1.5);
    Scene person;
    add_person(person, range, bearing, rng.uniform(0.0, 0.25));
    add_clusters(person, 1);

    Scene other;
    const double cx = range * std::cos(bearing), cy = range * std::sin(bearing);
    switch (i % 3) {
      case 0: {
        const double a = rng.uniform(0.0, 3.14), len = rng.uniform(1.0, 3.0);
        other.add(Wall{cx - len * std::cos(a), cy - len * std::sin(a), cx + len * std::cos(a),
                       cy + len * std::sin(a)});
        break;
      }
      case 1:
        other.add(Circle{cx, cy, rng.uniform(0.25, 0.6)});
        break;
      default: {
        const double s = rng.uniform(0.4, 1.0);
        other.add(Wall{cx, cy, cx + s, cy - s});
        other.add(Wall{cx, cy, cx + s, cy + s});
        break;
      }
    }
    add_clusters(other, -1);
  }
  TrainingParams params;
  params.feature_set = set;
  return train_model(x, y, params);
}

}  // namespace

TEST_CASE("laser: the detector scores a person above a wall and a pole in one scan", "[laser][detector]") {
  LaserDetector detector(train_on_synthetic_scenes());
  Scene scene;
  const auto [leg, other_leg] = add_person(scene, 4.0, 0.2, 0.15);
  const int wall = scene.add(Wall{-2.0, 5.0, 6.0, 5.0});
  const int pole = scene.add(Circle{3.0, -2.0, 0.4});
  const auto cast = scene.cast();
  const auto detections = detector.detect(cast.scan);
  REQUIRE(detections.size() == 3);
  const auto find = [&](int shape) {
    const std::size_t beam = beams_hitting(cast.hit, shape).front();
    return std::find_if(detections.begin(), detections.end(), [&](const LaserDetection& d) {
      return std::find(d.cluster.indices.begin(), d.cluster.indices.end(), beam) != d.cluster.indices.end();
    });
  };
  REQUIRE(find(leg) != detections.end());
  REQUIRE(find(wall) != detections.end());
  REQUIRE(find(pole) != detections.end());
  CHECK(find(leg)->probability > 0.5);
  CHECK(find(wall)->probability < 0.5);
  CHECK(find(pole)->probability < 0.5);
  for (const auto& d : detections) {
    CHECK(d.probability == Approx(std::get<Model>(detector.classifier()).platt().probability(d.score)));
    CHECK(d.score == Approx(std::get<Model>(detector.classifier()).score(compute_features(d.cluster, FeatureSet::proposed))));
  }

  // A second scan into the same output gives the same answer.
  std::vector<LaserDetection> reused;
  detector.detect(cast.scan, reused);
  detector.detect(cast.scan, reused);
  REQUIRE(reused.size() == detections.size());
  for (std::size_t i = 0; i < reused.size(); ++i) CHECK(reused[i].score == detections[i].score);
}

TEST_CASE("laser: a detector whose model reads the context computes it over all clusters of the scan",
          "[laser][detector][context]") {
  const Model model = train_on_synthetic_scenes(FeatureSet::proposed_context);
  REQUIRE(model.feature_set() == FeatureSet::proposed_context);
  LaserDetector detector(model);
  Scene scene;
  add_person(scene, 4.0, 0.2, 0.15);
  scene.add(Wall{-2.0, 5.0, 6.0, 5.0});
  scene.add(Circle{3.0, -2.0, 0.4});
  const auto cast = scene.cast();
  const auto detections = detector.detect(cast.scan);
  std::vector<Cluster> clusters;
  for (const auto& d : detections) clusters.push_back(d.cluster);
  REQUIRE(clusters.size() == 3);
  const auto contexts = compute_context_features(cast.scan, clusters);
  for (std::size_t i = 0; i < detections.size(); ++i) {
    CHECK(detections[i].score ==
          Approx(model.score(compute_features(clusters[i], contexts[i], FeatureSet::proposed_context))));
  }
  // A scan with fewer clusters into the same output, then the first again: the same answers.
  std::vector<LaserDetection> reused;
  detector.detect(cast.scan, reused);
  Scene alone;
  alone.add(Circle{2.0, 0.0, 0.3});
  detector.detect(alone.cast().scan, reused);
  REQUIRE(reused.size() == 1);
  detector.detect(cast.scan, reused);
  REQUIRE(reused.size() == detections.size());
  for (std::size_t i = 0; i < reused.size(); ++i) CHECK(reused[i].score == detections[i].score);
}
