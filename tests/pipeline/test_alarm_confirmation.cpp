// The k-of-n alarm confirmation (docs/alarms.md, "Confirmed alarms"), alone and in the pipeline.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "replayed_cycles.hpp"
#include "ugvwatch/pipeline/alarm_confirmation.hpp"

using namespace ugvwatch;
using pipeline::AlarmConfirmation;
using pipeline::SeenHuman;

namespace {

bool update(AlarmConfirmation& c, std::vector<SeenHuman> humans) {
  return c.update(humans);
}

}  // namespace

TEST_CASE("alarm confirmation: 1 of 1 alarms on every human in the zone and on nothing else",
          "[pipeline][alarm]") {
  AlarmConfirmation c;
  CHECK(update(c, {{2.0, 0.0, true}}));
  CHECK_FALSE(update(c, {}));
  CHECK_FALSE(update(c, {{2.0, 0.0, false}}));
  CHECK(update(c, {{7.0, 3.0, true}}));
}

TEST_CASE("alarm confirmation: k of n counts the scans with a human near the same place",
          "[pipeline][alarm]") {
  AlarmConfirmation c({.hits = 3, .scans = 5, .radius_m = 0.5});
  // A flicker: one scan here, one there, never twice near one place.
  CHECK_FALSE(update(c, {{1.0, 0.0, true}}));
  CHECK_FALSE(update(c, {{3.0, 0.0, true}}));
  CHECK_FALSE(update(c, {}));
  CHECK_FALSE(update(c, {{5.0, 0.0, true}}));
  // A person at (2, 1), walking slowly: the third sighting within 0.5 m confirms it, with a gap.
  c.reset();
  CHECK_FALSE(update(c, {{2.0, 1.0, true}}));
  CHECK_FALSE(update(c, {}));
  CHECK_FALSE(update(c, {{2.1, 1.0, true}}));
  CHECK(update(c, {{2.2, 1.0, true}}));
  // Sightings older than the last 5 scans are forgotten: 2 old ones do not count any more.
  c.reset();
  CHECK_FALSE(update(c, {{4.0, 0.0, true}}));
  CHECK_FALSE(update(c, {{4.0, 0.0, true}}));
  for (int k = 0; k < 3; ++k) CHECK_FALSE(update(c, {}));
  CHECK_FALSE(update(c, {{4.0, 0.0, true}}));
  // Just beyond the radius is not near.
  c.reset();
  CHECK_FALSE(update(c, {{0.0, 0.0, true}}));
  CHECK_FALSE(update(c, {{0.0, 0.51, true}}));
  CHECK_FALSE(update(c, {{0.0, 1.02, true}}));
}

TEST_CASE("alarm confirmation: sightings outside the zone count, an alarm needs one inside",
          "[pipeline][alarm]") {
  AlarmConfirmation c({.hits = 2, .scans = 3, .radius_m = 0.5});
  CHECK_FALSE(update(c, {{10.2, 0.0, false}}));  // walking in from beyond the zone's edge
  CHECK(update(c, {{9.9, 0.0, true}}));
  CHECK_FALSE(update(c, {{9.9, 0.0, false}}));  // the zone was shrunk, say: nothing inside
}

TEST_CASE("alarm confirmation: options outside 1 <= hits <= scans, radius > 0 are refused",
          "[pipeline][alarm]") {
  CHECK_THROWS_AS(AlarmConfirmation({.hits = 0, .scans = 1, .radius_m = 0.5}), std::invalid_argument);
  CHECK_THROWS_AS(AlarmConfirmation({.hits = 3, .scans = 2, .radius_m = 0.5}), std::invalid_argument);
  CHECK_THROWS_AS(AlarmConfirmation({.hits = 1, .scans = 1, .radius_m = 0.0}), std::invalid_argument);
}

TEST_CASE("pipeline: a confirmed alarm comes k - 1 scans after the first human, on the same cycles' humans",
          "[pipeline][alarm]") {
  // The static gym's people, as the simulator-only model sees them: with 3 of 3 the first two
  // cycles that hold a human in the zone raise no alarm, and from then on a cycle alarms exactly
  // when it and the two before it had a human near one of its humans in the zone.
  const auto run = [](pipeline::AlarmConfirmationOptions confirm) {
    pipeline::PipelineOptions options;
    options.alarm_confirmation = confirm;
    options.zone = pipeline::AlarmZone{-30.0, 30.0, -30.0, 30.0};  // the whole gym
    return testing::replayed_cycles(options, sim::ScenarioKind::gym_static, 5, 40);
  };
  const auto plain = run({});
  const auto confirmed = run({.hits = 3, .scans = 3, .radius_m = 0.5});
  REQUIRE(plain.size() == 40);
  REQUIRE(confirmed.size() == 40);
  std::size_t first_alarm = plain.size();
  for (std::size_t k = 0; k < plain.size(); ++k) {
    REQUIRE(plain[k].clusters.size() == confirmed[k].clusters.size());
    for (std::size_t i = 0; i < plain[k].clusters.size(); ++i)
      CHECK(plain[k].clusters[i].human == confirmed[k].clusters[i].human);  // humans unfiltered
    if (plain[k].alarm && first_alarm == plain.size()) first_alarm = k;
    if (confirmed[k].alarm) CHECK(plain[k].alarm);  // confirmation only ever removes alarms
  }
  REQUIRE(first_alarm + 2 < plain.size());
  CHECK_FALSE(confirmed[first_alarm].alarm);
  CHECK_FALSE(confirmed[first_alarm + 1].alarm);
  // Cycle by cycle, the rule written out over the plain cycles' humans.
  const auto near_a_human = [](const pipeline::CycleResult& cycle, const pipeline::ClusterResult& c) {
    for (const auto& o : cycle.clusters)
      if (o.human && std::hypot(o.x - c.x, o.y - c.y) <= 0.5) return true;
    return false;
  };
  std::size_t confirmed_alarms = 0, plain_alarms = 0;
  for (std::size_t k = 0; k < plain.size(); ++k) {
    bool expected = false;
    for (const auto& c : plain[k].clusters)
      expected = expected || (c.human && c.in_zone && k >= 2 && near_a_human(plain[k - 1], c) &&
                              near_a_human(plain[k - 2], c));
    INFO("cycle " << k);
    CHECK(confirmed[k].alarm == expected);
    confirmed_alarms += confirmed[k].alarm ? 1 : 0;
    plain_alarms += plain[k].alarm ? 1 : 0;
  }
  CHECK(confirmed_alarms > 0);
  CHECK(confirmed_alarms < plain_alarms);
}
