// Classifiers side by side on held-out real time blocks (ugvwatch eval --held-out): the threshold
// rule, the model directories, and a comparison of a boosted model with the cutout network on the
// real recordings, checked against the scoring of the boosted model's features.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/real_laser_dir.hpp"
#include "support/temp_dir.hpp"
#include "ugvwatch/evaluation/held_out_comparison.hpp"
#include "ugvwatch/evaluation/real_scans.hpp"
#include "ugvwatch/laser/model_io.hpp"

using ugvwatch::testing::TempDir;

namespace ev = ugvwatch::evaluation;
namespace fs = std::filesystem;
using Approx = Catch::Detail::Approx;

namespace {

fs::path model(const std::string& name) {
  return fs::path(UGVWATCH_SOURCE_DIR) / "models" / name;
}

// A block with the given best P per leg and P of every empty-room cluster, over `scans` empty scans.
ev::ScanLevelScores block(std::vector<double> legs, std::vector<double> empty, std::size_t scans) {
  ev::ScanLevelScores s;
  s.leg_best = std::move(legs);
  s.empty_p = std::move(empty);
  s.empty_scans = scans;
  return s;
}

void touch(const fs::path& p) {
  std::ofstream(p) << "x\n";
}

}  // namespace

TEST_CASE("held-out operating point: each block is counted at the threshold the other blocks give",
          "[evaluation][held-out]") {
  // Target 0.1 false humans per scan. Blocks 1 and 2 together: 20 empty scans, so 2 false humans
  // are allowed; their empty-room P sorted: 0.9, 0.8, 0.7, 0.6 -> the threshold is just above 0.7.
  const std::vector<ev::ScanLevelScores> blocks{
      block({0.95, 0.75, 0.5}, {0.85, 0.72}, 10),  // block 0
      block({0.9, 0.2}, {0.9, 0.6}, 10),           // block 1
      block({0.8}, {0.8, 0.7}, 10),                // block 2
  };
  const auto p = ev::held_out_operating_point(blocks, 0.1);
  REQUIRE(p.thresholds.size() == 3);
  CHECK(p.thresholds[0] > 0.7);
  CHECK(p.thresholds[0] < 0.7 + 1e-9);
  // Block 0 at that threshold: legs 0.95 and 0.75 found, 0.5 not; both of its empty-room clusters
  // (0.85, 0.72) count as false humans.
  CHECK(p.found[0] == Approx(2.0 / 3.0));
  CHECK(p.false_per_scan[0] == Approx(0.2));
  // Block 1: blocks 0 and 2 give 0.85, 0.8, 0.72, 0.7: just above 0.72. Block 2: 0.9, 0.85, 0.72,
  // 0.6: just above 0.72.
  CHECK(p.thresholds[1] == Approx(0.72));
  CHECK(p.thresholds[2] == Approx(0.72));
  CHECK(p.legs == 6);
  CHECK(p.legs_found == 2 + 1 + 1);
  CHECK(p.empty_scans == 30);
  CHECK(p.false_humans == 2 + 1 + 1);
  CHECK(p.found_share() == Approx(4.0 / 6.0));
  CHECK(p.false_share() == Approx(4.0 / 30.0));
  CHECK_THROWS_AS(ev::held_out_operating_point(std::span(blocks).first(1), 0.1), std::invalid_argument);
}

TEST_CASE("held-out models: one per block and one for all, or a clear error", "[evaluation][held-out]") {
  const TempDir dir;
  touch(dir.path() / "block-0.txt");
  touch(dir.path() / "block-1.cnn");
  touch(dir.path() / "notes.md");
  touch(dir.path() / "block-0.txt.log");  // a training log beside its model
  SECTION("a block without its model is named") {
    try {
      (void)ev::find_held_out_classifier("net", dir.path(), 3);
      FAIL("no error");
    } catch (const std::invalid_argument& e) {
      CHECK_THAT(e.what(), Catch::Contains("no block-2.*"));
      CHECK_THAT(e.what(), Catch::Contains("net"));
    }
  }
  SECTION("complete, with the model for all blocks") {
    touch(dir.path() / "block-2.ens");
    touch(dir.path() / "all.txt");
    const auto c = ev::find_held_out_classifier("net", dir.path(), 3);
    REQUIRE(c.per_block.size() == 3);
    CHECK(c.per_block[1].filename() == "block-1.cnn");
    REQUIRE(c.all);
    CHECK(c.all->filename() == "all.txt");
  }
  SECTION("a block beyond the blocks, or two models for one block") {
    touch(dir.path() / "block-2.txt");
    touch(dir.path() / "block-3.txt");
    CHECK_THROWS_WITH(ev::find_held_out_classifier("net", dir.path(), 3),
                      Catch::Contains("block-3.txt") && Catch::Contains("cut into 3 blocks"));
    fs::remove(dir.path() / "block-3.txt");
    touch(dir.path() / "block-2.cnn");
    CHECK_THROWS_WITH(ev::find_held_out_classifier("net", dir.path(), 3),
                      Catch::Contains("two models for block 2"));
  }
}

TEST_CASE("held-out comparison: boosting and the cutout network on the real recordings' blocks",
          "[evaluation][held-out][real]") {
  const auto real = ugvwatch::testing::real_laser_test_dir().value_or(std::filesystem::path{});
  if (real.empty()) {
    WARN("real laser recordings not found: set UGVWATCH_REAL_LASER_DIR; test skipped");
    return;
  }
  // The same model for every block keeps the test short; the comparison cannot tell, and the
  // boosted scores can then be checked against the corpus' own scoring of the model's features.
  const TempDir dir;
  for (const std::string name : {"boosted", "net"}) fs::create_directories(dir.path() / name);
  for (int k = 0; k < 4; ++k) {
    fs::copy_file(model("laser-model-sim.txt"),
                  dir.path() / "boosted" / ("block-" + std::to_string(k) + ".txt"));
    fs::copy_file(model("laser-cnn-cluster.cnn"),
                  dir.path() / "net" / ("block-" + std::to_string(k) + ".cnn"));
  }
  fs::copy_file(model("laser-cnn-cluster.cnn"), dir.path() / "net" / "all.cnn");

  ev::HeldOutComparisonPlan plan;
  ev::RealCorpusOptions options;
  options.keep_scans = true;
  const auto corpus = ev::load_real_corpus(real, plan.segmentation, options);
  plan.corpus = &corpus;
  plan.classifiers.push_back(ev::find_held_out_classifier("boosted", dir.path() / "boosted", 4));
  plan.classifiers.push_back(ev::find_held_out_classifier("net", dir.path() / "net", 4));
  plan.simulated.push_back({"gym_static", 101, 20, 10, {}});
  plan.simulated.push_back({"cluttered_room", 101, 5, 10, {}});  // furniture, nobody in it
  plan.timing_repeats = 10;
  const auto results = ev::compare_held_out(plan);
  REQUIRE(results.size() == 2);

  const auto& boosted = results[0];
  CHECK(boosted.kind == "boosted");
  CHECK(results[1].kind == "cnn-cluster");
  const auto sim_model = ugvwatch::laser::load_model(model("laser-model-sim.txt"));
  for (std::size_t k = 0; k < 4; ++k) {
    INFO("block " << k);
    const auto expected = ev::score_corpus(corpus, ev::BlockFilter::just(k), sim_model);
    const auto& got = boosted.blocks[k];
    REQUIRE(got.leg_best.size() == expected.leg_best.size());
    REQUIRE(got.empty_p.size() == expected.empty_p.size());
    CHECK(got.empty_scans == expected.empty_scans);
    for (std::size_t i = 0; i < got.leg_best.size(); ++i)
      CHECK(got.leg_best[i] == Approx(expected.leg_best[i]).margin(1e-9));
    for (std::size_t i = 0; i < got.empty_p.size(); ++i)
      CHECK(got.empty_p[i] == Approx(expected.empty_p[i]).margin(1e-9));
  }
  // Every block has legs and empty-room scans, and the operating points are those of the rule.
  for (const auto& r : results) {
    REQUIRE(r.points.size() == 3);
    for (std::size_t i = 0; i < 3; ++i) {
      const auto again = ev::held_out_operating_point(r.blocks, plan.targets[i]);
      CHECK(r.points[i].legs_found == again.legs_found);
      CHECK(r.points[i].false_humans == again.false_humans);
      CHECK(r.points[i].legs > 500);
      CHECK(r.points[i].empty_scans > 400);
    }
    // A stricter false rate never finds more legs.
    CHECK(r.points[0].legs_found <= r.points[2].legs_found);
    CHECK(r.held_out_ece > 0.0);
    CHECK(r.held_out_ece < 1.0);
    REQUIRE(r.ms_per_scan);
    CHECK(*r.ms_per_scan > 0.0);
  }
  // Only the network has a model for all blocks: it alone is scored on the simulated scene.
  CHECK(boosted.simulated.empty());
  REQUIRE(results[1].simulated.size() == 2);
  CHECK(results[1].simulated[0].empty_scans == 20);
  CHECK(!results[1].simulated[0].leg_best.empty());
  CHECK(results[1].simulated[1].leg_best.empty());
  CHECK(results[1].simulated[1].empty_p.size() > 20);

  ev::Report report;
  const TempDir out;
  ev::add_held_out_comparison(report, out.path(), plan, results);
  const auto markdown = report.markdown();
  CHECK_THAT(markdown, Catch::Contains("| boosted | boosted |"));
  CHECK_THAT(markdown, Catch::Contains("| net | cnn-cluster |"));
  CHECK_THAT(markdown, Catch::Contains("no people in view"));
  CHECK(fs::file_size(out.path() / "det_held_out.png") > 1000);
  CHECK(fs::file_size(out.path() / "reliability_held_out.png") > 1000);

  SECTION("a corpus loaded without its scans is refused") {
    const auto bare = ev::load_real_corpus(real, plan.segmentation);
    auto without = plan;
    without.corpus = &bare;
    CHECK_THROWS_WITH(ev::compare_held_out(without), Catch::Contains("keep_scans"));
  }
}
