#include "ugvwatch/evaluation/training_scenes.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "ugvwatch/sim/random.hpp"
#include "ugvwatch/sim/random_body.hpp"
#include "ugvwatch/sim/world.hpp"

namespace ugvwatch::evaluation {

namespace {

using sim::Box2;
using sim::Rng;
using sim::Vec2;
namespace materials = sim::materials;
namespace build = sim::build;

constexpr double kPi = std::numbers::pi;

// Wider than the scenarios' ranges, so that the classifier meets more body shapes than it is
// evaluated on.
const sim::BodyRanges kTrainingBodies{.height_m = {1.55, 1.95},
                                      .thigh_radius_m = {0.060, 0.090},
                                      .knee_radius_m = {0.045, 0.062},
                                      .calf_radius_m = {0.045, 0.062},
                                      .hip_half_width_m = {0.08, 0.11},
                                      .step_factor = {0.85, 1.1},
                                      .stance_half_spread_m = {0.08, 0.16},
                                      .skirt_below = 0.12,
                                      .skirt_hem_m = {0.40, 0.60},
                                      .coat_below = 0.22,
                                      .coat_hem_m = {0.50, 0.70},
                                      .bag_probability = 0.2,
                                      .dark_clothing_probability = 0.25};

Vec2 random_point(Rng& rng, Box2 area) {
  return {rng.uniform(area.min.x, area.max.x), rng.uniform(area.min.y, area.max.y)};
}

void add_person(sim::Scene& scene, Rng& rng, sim::PersonSpec spec) {
  const int id = static_cast<int>(scene.people.size());
  const sim::ObjectId object =
      scene.world.add_object(sim::ObjectKind::person, "person " + std::to_string(id));
  spec.body = sim::random_body(rng, kTrainingBodies);
  spec.gait_phase0 = rng.uniform();
  spec.sway_phase_rad = rng.uniform(0.0, 2.0 * kPi);
  scene.people.emplace_back(id, object, std::move(spec));
}

// A point for furniture: inside the room, off the robot's strip |y| < strip.
Vec2 furniture_point(Rng& rng, Box2 room, double strip) {
  const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
  return {rng.uniform(room.min.x + 0.5, room.max.x - 0.5), side * rng.uniform(strip, room.max.y - 0.4)};
}

void add_clutter(sim::Scene& scene, Rng& rng, Box2 room, double strip) {
  auto& w = scene.world;
  const int count = rng.uniform_int(8, 24);
  for (int k = 0; k < count; ++k) {
    const Vec2 at = furniture_point(rng, room, strip);
    const double heading = rng.uniform(0.0, kPi);
    switch (rng.uniform_int(0, 9)) {
      case 0: {  // a table with chairs around it
        const double length = rng.uniform(0.8, 1.8);
        const double width = rng.uniform(0.6, 1.0);
        build::table(w, at, heading, length, width);
        const int chairs = rng.uniform_int(0, 4);
        for (int c = 0; c < chairs; ++c) {
          const double a = heading + c * kPi / 2 + rng.uniform(-0.3, 0.3);
          const double d = 0.55 + 0.5 * (c % 2 == 0 ? length : width) / 2;
          build::chair(w, {at.x + d * std::cos(a), at.y + d * std::sin(a)}, a + kPi);
        }
        break;
      }
      case 1:
        build::chair(w, at, heading);
        break;
      case 2:
        build::box(w, at, rng.uniform(0.25, 1.2), rng.uniform(0.25, 0.8), heading, rng.uniform(0.3, 1.3),
                   rng.bernoulli(0.5) ? materials::wood() : materials::painted_wall());
        break;
      case 3:
        build::bin(w, at);
        break;
      case 4:
        build::round_column(w, at, rng.uniform(0.08, 0.35), 3.0, materials::concrete());
        break;
      case 5:
        build::square_column(w, at, rng.uniform(0.2, 0.6), heading, 3.0, materials::painted_wall());
        break;
      case 6:
        build::bench(w, at, heading, rng.uniform(1.0, 2.0));
        break;
      case 7: {  // a partition wall or cabinet front: a segment with open ends
        const double len = rng.uniform(0.6, 3.0);
        const Vec2 d{std::cos(heading) * len / 2, std::sin(heading) * len / 2};
        const std::vector<Vec2> line{{at.x - d.x, at.y - d.y}, {at.x + d.x, at.y + d.y}};
        build::wall(w, line, rng.uniform(1.0, 2.5),
                    rng.bernoulli(0.5) ? materials::wood() : materials::painted_wall());
        break;
      }
      case 8:
        build::pole(w, at, rng.uniform(0.02, 0.06), rng.uniform(1.0, 2.5));
        break;
      default:  // a small thing on the floor: a bag, a crate, a plant pot
        build::box(w, at, rng.uniform(0.15, 0.45), rng.uniform(0.15, 0.45), heading, rng.uniform(0.2, 0.9),
                   rng.bernoulli(0.5) ? materials::dark_rubber() : materials::wood());
        break;
    }
  }
}

}  // namespace

sim::Scene cluttered_room(std::uint64_t seed) {
  Rng rng(seed ^ 0x636c7574746572ULL);
  sim::Scene scene;
  const double length = rng.uniform(6.0, 16.0);
  const double half_width = rng.uniform(2.5, 6.0);
  const Box2 room{{-1.5, -half_width}, {length - 1.5, half_width}};
  build::room(scene.world, room, 3.0, rng.bernoulli(0.5) ? materials::painted_wall() : materials::concrete());
  scene.world.set_ground_material(materials::gym_floor());
  const double strip = 0.9;
  add_clutter(scene, rng, room, strip);

  if (rng.bernoulli(0.5)) {
    scene.robot = sim::RobotTrajectory::stationary({0.0, 0.0}, rng.uniform(-0.3, 0.3));
  } else {
    sim::DriveLimits limits;
    limits.cruise_speed_mps = rng.uniform(0.25, 0.75);
    scene.robot = sim::RobotTrajectory::loop(
        {{0.0, rng.uniform(-0.3, 0.3)}, {std::max(1.5, length - 4.0), 0.0}}, limits);
    scene.attitude.vibration = {{0.0015, 3.1}, {0.0010, 7.3}, {0.0006, 13.0}};
    scene.attitude.bumps_per_metre = 0.1;
    scene.attitude.bump_amplitude_rad = 0.4 * kPi / 180.0;
  }
  scene.attitude.mount_pitch_rad = rng.uniform(-1.0, 1.0) * kPi / 180.0;

  const Box2 walk{{room.min.x + 0.5, room.min.y + 0.5}, {room.max.x - 0.5, room.max.y - 0.5}};
  const int walkers = rng.uniform_int(0, 3);
  for (int k = 0; k < walkers; ++k) {
    sim::PersonSpec spec;
    const int points = rng.uniform_int(3, 5);
    for (int p = 0; p < points; ++p) {
      spec.route.push_back(
          {random_point(rng, walk), rng.uniform(0.6, 1.5), rng.bernoulli(0.3) ? rng.uniform(0.5, 3.0) : 0.0});
    }
    spec.loop = true;
    spec.start_offset_s = rng.uniform(0.0, 20.0);
    add_person(scene, rng, spec);
  }
  const int standing = rng.uniform_int(0, 2);
  for (int k = 0; k < standing; ++k) {
    sim::PersonSpec spec;
    spec.route = {sim::Waypoint{random_point(rng, walk), 1.0, 0.0}};
    spec.loop = false;
    spec.standing_heading_rad = rng.uniform(-kPi, kPi);
    add_person(scene, rng, spec);
  }
  return scene;
}

std::vector<std::string> scene_names() {
  std::vector<std::string> names;
  for (const auto kind : {sim::ScenarioKind::walls_and_cylinders, sim::ScenarioKind::gym_static,
                          sim::ScenarioKind::gym_moving, sim::ScenarioKind::outdoor_moving}) {
    names.emplace_back(sim::to_string(kind));
  }
  names.emplace_back("cluttered_room");
  return names;
}

bool is_scene_name(std::string_view name) {
  return name == "cluttered_room" || sim::scenario_from_string(name).has_value();
}

sim::Scene make_scene(std::string_view name, std::uint64_t seed) {
  if (name == "cluttered_room") return cluttered_room(seed);
  if (const auto kind = sim::scenario_from_string(name)) return sim::make_scenario(*kind, seed);
  throw std::invalid_argument(
      "unknown scene '" + std::string(name) +
      "' (walls_and_cylinders, gym_static, gym_moving, outdoor_moving, cluttered_room)");
}

}  // namespace ugvwatch::evaluation
