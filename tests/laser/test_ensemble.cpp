// An ensemble model file: members of either kind, read relative to the file, their probabilities
// mixed by weight; and the files a user may get wrong.
#include <catch2/catch.hpp>

#include "scene.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/laser/classifier.hpp"
#include "ugvwatch/laser/laser_detector.hpp"
#include "ugvwatch/laser/model_io.hpp"

using namespace ugvwatch;
using namespace ugvwatch::laser;
using namespace ugvwatch::laser::testing;
using ugvwatch::testing::TempDir;

namespace {

const std::filesystem::path kModels = std::filesystem::path(UGVWATCH_SOURCE_DIR) / "models";

Scan people_and_a_pole() {
  Scene scene;
  add_person(scene, 2.0, 0.3, 0.1);
  add_person(scene, 4.5, -0.6, 0.2);
  scene.add(Circle{3.0, 1.5, 0.05});
  return scene.cast().scan;
}

std::string refused(const std::filesystem::path& path) {
  try {
    (void)load_classifier(path);
  } catch (const ModelFileError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST_CASE("An ensemble's P_laser is the weighted mean of its members' P_laser") {
  TempDir dir;
  std::filesystem::copy_file(kModels / "laser-cnn-cluster.cnn", dir.path() / "net.cnn");
  const auto ensemble = dir.write("mix.ens", "ugvwatch-laser-ensemble 1\n# boosted and the network\nmember 3 " +
                                                 (kModels / "laser-model.txt").string() + "\nmember 1 net.cnn\n");
  const auto loaded = load_classifier(ensemble);
  REQUIRE(std::holds_alternative<Ensemble>(loaded));
  CHECK(classifier_kind(loaded) == "ensemble(boosted 0.75, cnn-cluster 0.25)");

  const Scan scan = people_and_a_pole();
  LaserDetector mixed(loaded);
  LaserDetector boosted(load_classifier(kModels / "laser-model.txt"));
  LaserDetector network(load_classifier(dir.path() / "net.cnn"));
  const auto m = mixed.detect(scan);
  const auto b = boosted.detect(scan);
  const auto n = network.detect(scan);
  REQUIRE(m.size() >= 3);  // two people (or their legs) and the pole
  REQUIRE(m.size() == b.size());
  REQUIRE(m.size() == n.size());
  for (std::size_t i = 0; i < m.size(); ++i) {
    CHECK(m[i].cluster.centroid == b[i].cluster.centroid);
    CHECK(m[i].probability == Approx(0.75 * b[i].probability + 0.25 * n[i].probability).margin(1e-12));
    CHECK(m[i].score == Approx(std::log(m[i].probability / (1.0 - m[i].probability))).margin(1e-9));
  }
}

TEST_CASE("Ensemble files a user may get wrong are refused, naming the line") {
  TempDir dir;
  const std::string boosted = (kModels / "laser-model.txt").string();
  CHECK_THAT(refused(dir.write("one.ens", "ugvwatch-laser-ensemble 1\nmember 1 " + boosted + "\n")),
             Catch::Contains("at least two"));
  CHECK_THAT(refused(dir.write("w.ens", "ugvwatch-laser-ensemble 1\nmember 0 " + boosted + "\nmember 1 " + boosted + "\n")),
             Catch::Contains("w.ens:2:") && Catch::Contains("weight"));
  CHECK_THAT(refused(dir.write("gone.ens", "ugvwatch-laser-ensemble 1\nmember 1 " + boosted + "\nmember 1 gone.cnn\n")),
             Catch::Contains("gone.ens:3:") && Catch::Contains("gone.cnn") && Catch::Contains("cannot open"));
  (void)dir.write("inner.ens", "ugvwatch-laser-ensemble 1\nmember 1 " + boosted + "\nmember 1 " + boosted + "\n");
  CHECK_THAT(refused(dir.write("nested.ens", "ugvwatch-laser-ensemble 1\nmember 1 " + boosted + "\nmember 1 inner.ens\n")),
             Catch::Contains("nested.ens:3:") && Catch::Contains("not a laser model"));
  CHECK_THAT(refused(dir.write("v2.ens", "ugvwatch-laser-ensemble 2\n")), Catch::Contains("version"));
  CHECK_THAT(refused(dir.write("junk.ens", "ugvwatch-laser-ensemble 1\nmembers 1 x\n")), Catch::Contains("junk.ens:2:"));
  CHECK_THAT(refused(dir.write("empty.txt", "")), Catch::Contains("not a laser model"));
}

TEST_CASE("The shipped ensemble scored in two halves, segment() then classify(), gives what detect() gives",
          "[laser][detector]") {
  const Scan scan = people_and_a_pole();
  LaserDetector whole(load_classifier(kModels / "laser-ensemble.txt"));
  LaserDetector halves(load_classifier(kModels / "laser-ensemble.txt"));
  const auto expected = whole.detect(scan);
  REQUIRE(expected.size() >= 3);

  std::vector<LaserDetection> out;
  halves.segment(scan, out);
  REQUIRE(out.size() == expected.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    CHECK(out[i].cluster.indices == expected[i].cluster.indices);
    CHECK(out[i].probability == 0.0);  // nothing of the last scan's scores is left to read
  }
  halves.classify(scan, out);
  for (std::size_t i = 0; i < out.size(); ++i) {
    CHECK(out[i].score == expected[i].score);
    CHECK(out[i].probability == expected[i].probability);
  }

  // Detections that are not the last segment()'s are refused, not scored as something else.
  out.pop_back();
  CHECK_THROWS_WITH(halves.classify(scan, out), Catch::Contains("not the last segment()'s"));
}
