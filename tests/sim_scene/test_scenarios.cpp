#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "scene_fixtures.hpp"

using namespace ugvwatch::sim;
using namespace ugvwatch::sim::testing;

namespace {

constexpr ScenarioKind all_kinds[] = {ScenarioKind::walls_and_cylinders, ScenarioKind::gym_static,
                                      ScenarioKind::gym_moving, ScenarioKind::outdoor_moving};

bool same(const SimulatedScan& a, const SimulatedScan& b) {
  if (a.scan != b.scan || a.beams.size() != b.beams.size() || a.people.size() != b.people.size())
    return false;
  for (std::size_t i = 0; i < a.beams.size(); ++i)
    if (a.beams[i].kind != b.beams[i].kind || a.beams[i].object != b.beams[i].object ||
        a.beams[i].person != b.beams[i].person || a.beams[i].true_range_m != b.beams[i].true_range_m)
      return false;
  return true;
}

}  // namespace

TEST_CASE("sim_scene: scenario names round-trip", "[sim][scenario]") {
  for (const auto kind : all_kinds) CHECK(scenario_from_string(to_string(kind)) == kind);
  CHECK_FALSE(scenario_from_string("gym"));
  CHECK_FALSE(scenario_from_string(""));
}

TEST_CASE("sim_scene: same seed, same scans, another seed, other scans", "[sim][scenario][determinism]") {
  for (const auto kind : all_kinds) {
    SceneSimulator a(kind, 77);
    SceneSimulator b(kind, 77);
    SceneSimulator c(kind, 78);
    for (int k = 0; k < 3; ++k) {
      const SimulatedScan sa = a.next_scan();
      const SimulatedScan sb = b.next_scan();
      const SimulatedScan sc = c.next_scan();
      REQUIRE(same(sa, sb));
      CHECK(sa.scan.ranges_mm != sc.scan.ranges_mm);
    }
    // A scan depends only on its time, not on what was rendered before: `a` has delivered scans
    // 0..2, so 40 more bring it to scan 43.
    SceneSimulator d(kind, 77);
    const SimulatedScan late = d.scan_at(43 * 25'000'000LL);
    for (int k = 0; k < 40; ++k) a.next_scan();
    const SimulatedScan in_order = a.next_scan();
    CHECK(in_order.scan.seq == 43);
    CHECK(same(late, in_order));
  }
}

TEST_CASE("sim_scene: scenario contents follow the data sets they model", "[sim][scenario]") {
  SECTION("gym_static: a static robot, one person at a time") {
    SceneSimulator sim(ScenarioKind::gym_static, 5);
    CHECK(sim.scene().people.size() == 6);
    std::set<int> seen;
    for (double t = 0.0; t < 400.0; t += 0.5) {
      const SimulatedScan s = sim.scan_at(static_cast<std::int64_t>(t * 1e9));
      REQUIRE(s.people.size() <= 1);
      REQUIRE(s.robot.pose.speed_mps == 0.0);
      for (const auto& p : s.people) {
        seen.insert(p.id);
        REQUIRE(p.position_laser.x > 0.0);  // in front of the robot
      }
    }
    CHECK(seen.size() >= 3);
  }
  SECTION("gym_moving: 0.25-0.50 m/s, several people, some standing") {
    SceneSimulator sim(ScenarioKind::gym_moving, 5);
    double top_speed = 0.0;
    std::size_t most_people = 0;
    bool someone_stands = false;
    for (double t = 0.0; t < 120.0; t += 0.25) {
      const SimulatedScan s = sim.scan_at(static_cast<std::int64_t>(t * 1e9));
      top_speed = std::max(top_speed, s.robot.pose.speed_mps);
      most_people = std::max(most_people, s.people.size());
      for (const auto& p : s.people) someone_stands |= !p.walking;
    }
    CHECK(top_speed >= 0.25);
    CHECK(top_speed <= 0.50 + 1e-9);
    CHECK(most_people >= 6);
    CHECK(someone_stands);
  }
  SECTION("outdoor_moving: 0.50-0.75 m/s, people up to 30 m, heights 1.60-1.90 m") {
    SceneSimulator sim(ScenarioKind::outdoor_moving, 5);
    double top_speed = 0.0;
    double farthest_seen = 0.0;
    double most_pitch = 0.0;
    for (double t = 0.0; t < 60.0; t += 0.5) {
      const SimulatedScan s = sim.scan_at(static_cast<std::int64_t>(t * 1e9));
      top_speed = std::max(top_speed, s.robot.pose.speed_mps);
      most_pitch = std::max(most_pitch, std::abs(s.robot.attitude.pitch_rad));
      for (const auto& p : s.people) {
        REQUIRE(p.height_m >= 1.60);
        REQUIRE(p.height_m <= 1.90);
        if (p.beam_count > 0)
          farthest_seen = std::max(farthest_seen, std::hypot(p.position_laser.x, p.position_laser.y));
      }
    }
    CHECK(top_speed >= 0.50);
    CHECK(top_speed <= 0.75 + 1e-9);
    CHECK(farthest_seen > 15.0);
    CHECK(most_pitch > 0.5 * deg);
  }
}

TEST_CASE("sim_scene: every scenario puts labelled person returns into its scans", "[sim][scenario]") {
  for (const auto kind : all_kinds) {
    SceneSimulator sim(kind, 9);
    std::size_t person_beams = 0;
    for (int k = 0; k < 40; ++k) {
      const SimulatedScan s = sim.scan_at(k * 250'000'000LL);
      for (const auto& b : s.beams)
        if (b.person != no_person && (b.kind == ReturnKind::object || b.kind == ReturnKind::mixed))
          ++person_beams;
    }
    INFO(to_string(kind));
    CHECK(person_beams > 40);
  }
}
