// The real development set as training and evaluation see it: labels, clutter mining, time blocks,
// and the scan-level measures (legs found, false humans per empty-room scan) that the daemon's
// datagrams give.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "support/temp_dir.hpp"
#include "ugvwatch/evaluation/real_corpus.hpp"
#include "ugvwatch/evaluation/real_folds.hpp"
#include "ugvwatch/evaluation/real_scans.hpp"
#include "ugvwatch/evaluation/site_negatives.hpp"
#include "ugvwatch/evaluation/static_clutter.hpp"

using ugvwatch::testing::TempDir;

namespace ev = ugvwatch::evaluation;
using Approx = Catch::Detail::Approx;
using ugvwatch::laser::Point2;

namespace {

constexpr double kIncrement = 2.0 * std::numbers::pi / 1024.0;

// A scan of 768 beams from -135 deg: a wall at 4 m, and round objects (legs) of 0.12 m at `legs`.
std::string scan_line(double t, const std::vector<Point2>& legs, bool label) {
  std::string ranges;
  for (int i = 0; i < 768; ++i) {
    const double a = -2.356194490192345 + i * kIncrement;
    double r = 4.0;
    for (const Point2& leg : legs) {
      // Ray against a circle of radius 0.06 m.
      const double along = leg.x * std::cos(a) + leg.y * std::sin(a);
      const double off2 = leg.x * leg.x + leg.y * leg.y - along * along;
      if (along > 0 && off2 < 0.06 * 0.06) r = std::min(r, along - std::sqrt(0.06 * 0.06 - off2));
    }
    ranges += (i ? "," : "") + std::to_string(r);
  }
  std::string out =
      "{\"t\": " + std::to_string(t) +
      ", \"angle_min\": -2.356194490192345, \"angle_increment\": " + std::to_string(kIncrement) +
      ", \"range_min\": 0.02, \"range_max\": 11.0, \"ranges\": [" + ranges + "]";
  if (label) {
    out += ", \"legs\": [";
    for (std::size_t i = 0; i < legs.size(); ++i)
      out += (i ? ", [" : "[") + std::to_string(legs[i].x) + ", " + std::to_string(legs[i].y) + "]";
    out += "]";
  }
  return out + "}\n";
}

// A recording with people: a person walking across the arc, and a post at (2, 2) that never moves.
void write_people(const std::filesystem::path& dir, int scans) {
  std::ofstream raw(dir / "walk_1.jsonl");
  std::ofstream extracted(dir / "walk_1_extracted.jsonl");
  for (int k = 0; k < scans; ++k) {
    const Point2 leg{2.0, -0.4 + 0.8 * k / scans};
    const std::vector<Point2> objects{leg, {2.0, 2.0}};
    raw << scan_line(100.0 + k * 0.1, objects, false);
    // Labels name the legs in the arc only; the post is outside it.
    std::string line = scan_line(100.0 + k * 0.1, objects, false);
    line.insert(line.size() - 2,
                ", \"legs\": [[" + std::to_string(leg.x) + ", " + std::to_string(leg.y) + "]]");
    extracted << line;
  }
}

}  // namespace

TEST_CASE("occupancy map: fixed clutter is static, a walker is not", "[evaluation][real]") {
  ev::OccupancyMap map;
  ugvwatch::Scan scan;
  scan.geometry.angle_of_step0_rad = -0.5;
  scan.geometry.angle_increment_rad = 0.01;
  scan.geometry.min_range_mm = 20;
  scan.geometry.max_range_mm = 30000;
  for (int k = 0; k < 20; ++k) {
    scan.ranges_mm.assign(101, 3000);  // a wall-like arc at 3 m, always there
    for (int i = 0; i < 5; ++i)
      scan.ranges_mm[static_cast<std::size_t>(k * 5 + i)] = 1500;  // a walker sweeping
    map.add(scan);
  }
  CHECK(map.scans() == 20);
  CHECK(map.occupancy(ugvwatch::laser::point_from_polar(3.0, 0.0)) >= 0.9);
  const auto walker = ugvwatch::laser::make_cluster(
      {0, 1, 2}, {ugvwatch::laser::point_from_polar(1.5, -0.5), ugvwatch::laser::point_from_polar(1.5, -0.49),
                  ugvwatch::laser::point_from_polar(1.5, -0.48)});
  CHECK_FALSE(map.is_static(walker));
  const auto wall =
      ugvwatch::laser::make_cluster({50, 51, 52}, {ugvwatch::laser::point_from_polar(3.0, 0.0),
                                                   ugvwatch::laser::point_from_polar(3.0, 0.01),
                                                   ugvwatch::laser::point_from_polar(3.0, 0.02)});
  CHECK(map.is_static(wall));
}

TEST_CASE("real corpus: legs are people, fixed clutter outside the arc is mined, time blocks are contiguous",
          "[evaluation][real]") {
  const TempDir dir;
  write_people(dir.path(), 40);
  {
    std::ofstream neg(dir.path() / "negative_1.jsonl");
    for (int k = 0; k < 20; ++k) neg << scan_line(500.0 + k * 0.1, {{1.5, 0.3}}, false);
  }
  ev::RealCorpusOptions options;
  options.blocks = 4;
  const auto corpus = ev::load_real_corpus(dir.path(), {}, options);
  REQUIRE(corpus.recordings.size() == 2);
  const auto& neg = corpus.recordings[0];
  const auto& walk = corpus.recordings[1];
  CHECK(neg.name == "negative_1");
  CHECK_FALSE(neg.people);
  CHECK(walk.name == "walk_1_extracted");
  REQUIRE(walk.scans.size() == 40);
  std::size_t people = 0, clutter = 0;
  for (std::size_t s = 0; s < walk.scans.size(); ++s) {
    const auto& scan = walk.scans[s];
    CHECK(scan.block == std::min<std::size_t>(3, s * 4 / 40));  // 10 scans a block, in time order
    CHECK(scan.legs.size() == 1);
    for (const auto& c : scan.clusters) {
      if (c.label == 1) ++people;
      // The post at (2, 2): outside the arc, in the same place in every scan.
      if (c.label == -1 && !c.in_arc && std::hypot(c.centroid.x - 2.0, c.centroid.y - 2.0) < 0.2) ++clutter;
    }
  }
  CHECK(people == 40);
  CHECK(clutter == 40);
  // A leg at 2 m stands about 2 m in front of the 4 m wall: 4 m minus the range of its grazing
  // edge readings, a little under 2 m.
  for (const auto& scan : walk.scans)
    for (const auto& c : scan.clusters)
      if (c.label == 1) {
        CHECK(c.context.free_margin_m > 1.95);
        CHECK(c.context.free_margin_m <= ugvwatch::laser::kMaxFreeMarginM);
      }
  CHECK(walk.mined_static >= 40);
  for (const auto& scan : neg.scans)
    for (const auto& c : scan.clusters) CHECK(c.label == -1);

  // Training sets leave out what a filter excludes.
  const auto all = ev::real_training_set(corpus, {});
  const auto without_first = ev::real_training_set(corpus, ev::BlockFilter::all_but({0}));
  CHECK(without_first.size() < all.size());
  CHECK(without_first.scans() == all.scans() - 10 - 5);
  std::size_t i = 0;
  for (const auto& rec : corpus.recordings)
    for (const auto& scan : rec.scans)
      for (const auto& c : scan.clusters) {
        if (c.label == 0) continue;
        REQUIRE(i < all.size());
        CHECK(all.context(i) == c.context);
        CHECK(all.distance_m(i) == c.distance_m);
        ++i;
      }
  CHECK(i == all.size());
}

TEST_CASE("scan-level scores: legs found within 0.5 m, false humans per empty scan, the threshold for a rate",
          "[evaluation][real]") {
  ev::ScanLevelScores s;
  s.leg_best = {0.9, 0.8, 0.4, -1.0};
  s.empty_p = {0.95, 0.7, 0.6, 0.1, 0.1};
  s.empty_scans = 10;
  CHECK(s.found(0.5) == Approx(0.5));
  CHECK(s.found(0.0) == Approx(0.75));  // the leg with no cluster near it is never found
  CHECK(s.false_per_scan(0.5) == Approx(0.3));
  // At most 0.1 per scan over 10 scans: one false human allowed, so the threshold sits just above 0.7.
  const double t = s.threshold_for_false_rate(0.1);
  CHECK(t > 0.7);
  CHECK(t < 0.7 + 1e-9);
  CHECK(s.false_per_scan(t) == Approx(0.1));
  CHECK(s.threshold_for_false_rate(0.0) > 0.95);
  const auto det = s.det();
  REQUIRE_FALSE(det.empty());
  CHECK(det.front().threshold == Approx(0.95));
  CHECK(det.front().false_positive_rate == Approx(0.1));
  CHECK(det.front().miss_rate == Approx(1.0));
  for (std::size_t i = 1; i < det.size(); ++i) {
    CHECK(det[i].false_positive_rate >= det[i - 1].false_positive_rate);
    CHECK(det[i].miss_rate <= det[i - 1].miss_rate);
  }
}

TEST_CASE("real folds: no held-out block is ever trained on, and training is deterministic",
          "[evaluation][real]") {
  const TempDir dir;
  write_people(dir.path(), 60);
  {
    std::ofstream neg(dir.path() / "negative_1.jsonl");
    for (int k = 0; k < 60; ++k)
      neg << scan_line(500.0 + k * 0.1, {{1.5, 0.3 + 0.01 * k}, {3.0, -1.0}}, false);
  }
  ev::RealCorpusOptions options;
  options.blocks = 3;
  const auto corpus = ev::load_real_corpus(dir.path(), {}, options);
  const ev::LaserDataset no_simulation;
  ev::RealFoldsPlan plan;
  plan.simulated = &no_simulation;
  plan.corpus = &corpus;
  plan.recipes = {{0.0, 5, 2}};
  plan.target_false_per_scan = 0.1;
  const auto a = ev::run_real_folds(plan);
  const auto b = ev::run_real_folds(plan);
  REQUIRE(a.outer.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(a.outer[k].block == k);
    // Every leg of the held-out block is scored, by the model of that fold.
    std::size_t legs = 0;
    for (const auto& r : corpus.recordings)
      for (const auto& s : r.scans)
        if (s.block == k) legs += s.legs.size();
    CHECK(a.outer[k].scores.leg_best.size() == legs);
    CHECK(a.outer[k].scores.leg_best == b.outer[k].scores.leg_best);
    CHECK(a.outer[k].threshold == b.outer[k].threshold);
  }
  // The paper's recipe is compared too, at its own threshold.
  CHECK(a.all_blocks.size() == 2);
}

TEST_CASE("site negatives: fixed clutter of an empty minute is mined, someone walking through is left out",
          "[evaluation][real]") {
  // A standing vehicle: a post and a wall that are always there, a person crossing the view.
  std::vector<ugvwatch::Scan> scans;
  for (int k = 0; k < 50; ++k) {
    const auto file_line = scan_line(10.0 + k * 0.1, {{1.5, 1.0}, {2.0, -1.5 + 3.0 * k / 50.0}}, false);
    scans.push_back(ev::parse_real_scan(file_line, static_cast<std::uint64_t>(k)).scan);
  }
  const auto site = ev::mine_site_negatives(scans, {}, {}, 7);
  CHECK(site.scans == 50);
  CHECK(site.negatives.size() + site.left_out == site.clusters);
  CHECK(site.left_out >= 40);  // the walker, in (nearly) every scan
  std::size_t posts = 0, free = 0;
  for (std::size_t i = 0; i < site.negatives.size(); ++i) {
    CHECK(site.negatives.labels()[i] == -1);
    CHECK(site.negatives.origins()[i].run == 7);
    if (std::abs(site.negatives.distance_m(i) - std::hypot(1.5, 1.0)) < 0.1) {
      ++posts;
      // The post stands 2.2 m in front of the wall (the margin's cap), and still in front of the
      // walker when the walker passes just behind it.
      const double margin = site.negatives.context(i).free_margin_m;
      CHECK(margin > 0.5);
      if (margin == ugvwatch::laser::kMaxFreeMarginM) ++free;
    }
  }
  CHECK(posts == 50);
  CHECK(free >= 45);
}
