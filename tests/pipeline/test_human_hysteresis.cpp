// The laser decision's hysteresis over scans (docs/laser.md, "Keeping a person"), alone and in
// the pipeline.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "replayed_cycles.hpp"
#include "ugvwatch/pipeline/human_hysteresis.hpp"

using namespace ugvwatch;
using pipeline::HumanHysteresis;
using pipeline::SeenHuman;

namespace {

constexpr std::int64_t kMs = 1'000'000;

void scan(HumanHysteresis& h, std::int64_t stamp_ms, std::vector<SeenHuman> humans) {
  h.begin_scan(stamp_ms * kMs);
  h.end_scan(humans);
}

}  // namespace

TEST_CASE("hysteresis: a human is recent for `seconds` by the scans' stamps, near within the radius",
          "[pipeline][hysteresis]") {
  HumanHysteresis h({.keep_threshold = 0.3, .radius_m = 0.5, .seconds = 0.5});
  h.begin_scan(0);
  CHECK_FALSE(h.near_recent(1.0, 0.0));  // nothing seen yet
  h.end_scan(std::vector<SeenHuman>{{1.0, 0.0, true}});
  h.begin_scan(100 * kMs);
  CHECK(h.near_recent(1.0, 0.0));
  CHECK(h.near_recent(1.0, 0.49));
  CHECK_FALSE(h.near_recent(1.0, 0.51));
  h.end_scan({});
  h.begin_scan(500 * kMs);  // exactly `seconds` later: still recent
  CHECK(h.near_recent(1.0, 0.0));
  h.end_scan({});
  h.begin_scan(501 * kMs);
  CHECK_FALSE(h.near_recent(1.0, 0.0));
}

TEST_CASE("hysteresis: a stamp that goes back forgets every human", "[pipeline][hysteresis]") {
  HumanHysteresis h({.keep_threshold = 0.3, .radius_m = 0.5, .seconds = 0.5});
  scan(h, 1000, {{2.0, 2.0, false}});
  h.begin_scan(900 * kMs);
  CHECK_FALSE(h.near_recent(2.0, 2.0));
}

TEST_CASE("hysteresis: at 40 Hz more scans than the ring holds keep the newest", "[pipeline][hysteresis]") {
  HumanHysteresis h({.keep_threshold = 0.3, .radius_m = 0.1, .seconds = 2.0});
  for (int k = 0; k < 200; ++k) scan(h, 25 * k, {{static_cast<double>(k), 0.0, false}});
  h.begin_scan(25 * 200 * kMs);
  CHECK(h.near_recent(199.0, 0.0));
  CHECK(h.near_recent(121.0, 0.0));        // 80 scans back: 2 s at 40 Hz
  CHECK_FALSE(h.near_recent(119.0, 0.0));  // older than the ring
}

TEST_CASE("hysteresis: options outside radius > 0, seconds > 0 are refused", "[pipeline][hysteresis]") {
  CHECK_THROWS_AS(HumanHysteresis({.keep_threshold = 0.3, .radius_m = 0.0, .seconds = 0.5}),
                  std::invalid_argument);
  CHECK_THROWS_AS(HumanHysteresis({.keep_threshold = 0.3, .radius_m = 0.5, .seconds = 0.0}),
                  std::invalid_argument);
}

TEST_CASE(
    "pipeline: a cluster below the threshold is a human only near a recent human, and only from "
    "keep_threshold on",
    "[pipeline][hysteresis]") {
  const auto run = [](double threshold, pipeline::HysteresisOptions hysteresis) {
    pipeline::PipelineOptions options;
    options.laser_threshold = threshold;
    options.laser_hysteresis = hysteresis;
    return testing::replayed_cycles(options, sim::ScenarioKind::gym_moving, 3, 80);
  };
  const pipeline::HysteresisOptions keep{.keep_threshold = 0.3, .radius_m = 0.5, .seconds = 0.1};
  const auto plain = run(0.8, {});
  const auto kept = run(0.8, keep);
  REQUIRE(plain.size() == 80);
  REQUIRE(kept.size() == 80);
  // Cycle by cycle, the rule written out over the kept cycles' own humans of the last 0.1 s.
  std::size_t kept_only = 0;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    REQUIRE(kept[k].clusters.size() == plain[k].clusters.size());
    for (const auto& c : kept[k].clusters) {
      bool near_recent = false;
      for (std::size_t j = 0; j < k; ++j) {
        if (kept[k].stamp_ns - kept[j].stamp_ns > 100'000'000) continue;
        for (const auto& o : kept[j].clusters)
          near_recent = near_recent || (o.human && std::hypot(o.x - c.x, o.y - c.y) <= 0.5);
      }
      INFO("cycle " << k << " cluster " << c.index << " P " << c.p_laser);
      CHECK(c.human == (c.p_laser >= 0.8 || (c.p_laser >= 0.3 && near_recent)));
      CHECK(plain[k].clusters[c.index].human == (c.p_laser >= 0.8));
      if (c.human && c.p_laser < 0.8) ++kept_only;
    }
  }
  CHECK(kept_only > 0);  // the rule did keep some
}
