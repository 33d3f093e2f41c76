#include "ugvwatch/sim/scenarios.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ugvwatch/sim/random.hpp"
#include "ugvwatch/sim/random_body.hpp"

namespace ugvwatch::sim {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

Vec2 random_point(Rng& rng, Box2 area) {
  return {rng.uniform(area.min.x, area.max.x), rng.uniform(area.min.y, area.max.y)};
}

// A closed walk through random points of the area, at one speed with occasional stops. Walking
// speeds 0.9-1.6 m/s with a step length of about 0.41 of body height (random_body.hpp) make a
// cadence of 1.3-2.2 steps/s (docs/simulator.md).
std::vector<Waypoint> random_loop(Rng& rng, Box2 area, int points, double pause_probability) {
  std::vector<Waypoint> route;
  const double speed = rng.uniform(0.9, 1.6);
  for (int i = 0; i < points; ++i) {
    Waypoint w;
    w.position = random_point(rng, area);
    if (!route.empty() && norm(w.position - route.back().position) < 2.0)
      w.position = w.position + 2.0 * unit_vector(rng.uniform(0.0, 2.0 * std::numbers::pi));
    w.speed_mps = speed * rng.uniform(0.9, 1.1);
    w.pause_s = rng.bernoulli(pause_probability) ? rng.uniform(1.0, 5.0) : 0.0;
    route.push_back(w);
  }
  return route;
}

class PeopleBuilder {
 public:
  PeopleBuilder(Scene& scene, Rng& rng) : scene_(scene), rng_(rng) {}

  const Person& add(PersonSpec spec) {
    const int id = static_cast<int>(scene_.people.size());
    const ObjectId object = scene_.world.add_object(ObjectKind::person, "person " + std::to_string(id));
    spec.gait_phase0 = rng_.uniform();
    spec.sway_phase_rad = rng_.uniform(0.0, 2.0 * std::numbers::pi);
    scene_.people.emplace_back(id, object, std::move(spec));
    return scene_.people.back();
  }

  void walker(Box2 area, int points) {
    PersonSpec spec;
    spec.body = random_body(rng_);
    spec.route = random_loop(rng_, area, points, 0.2);
    spec.loop = true;
    const Person& p = add(spec);
    // Start somewhere along the loop so that people are spread out at time 0.
    scene_.people.back() =
        Person(p.id(), p.object_id(), with_offset(spec, rng_.uniform(0.0, p.route_duration_s())));
  }

  // Two people walking together: the second follows the first's route a little behind.
  void pair(Box2 area, int points) {
    PersonSpec lead;
    lead.body = random_body(rng_);
    lead.route = random_loop(rng_, area, points, 0.1);
    const Person& first = add(lead);
    const double offset = rng_.uniform(0.0, first.route_duration_s());
    scene_.people.back() = Person(first.id(), first.object_id(), with_offset(lead, offset));
    PersonSpec follower = lead;
    follower.body = random_body(rng_);
    const double speed = lead.route.front().speed_mps;
    add(with_offset(follower, offset - rng_.uniform(0.6, 1.0) / speed));
  }

  void stander(Vec2 where, double facing_rad) {
    PersonSpec spec;
    spec.body = random_body(rng_);
    spec.route = {Waypoint{where, 1.0, 0.0}};
    spec.loop = false;
    spec.standing_heading_rad = facing_rad;
    spec.presence_period_s = 1.0;  // present all the time: the one-waypoint route lasts its whole period
    add(spec);
  }

 private:
  static PersonSpec with_offset(PersonSpec spec, double offset_s) {
    spec.start_offset_s = offset_s;
    return spec;
  }

  Scene& scene_;
  Rng& rng_;
};

std::vector<VibrationComponent> vibration(double scale) {
  return {{0.15 * deg * scale, 3.1}, {0.08 * deg * scale, 7.3}, {0.05 * deg * scale, 13.0}};
}

Scene walls_and_cylinders(std::uint64_t seed) {
  Rng rng(seed);
  Scene scene;
  build::room(scene.world, Box2{{-4.0, -7.0}, {16.0, 7.0}}, 3.0, materials::painted_wall());
  build::round_column(scene.world, {5.0, 1.5}, 0.30, 3.0, materials::concrete());
  build::round_column(scene.world, {8.0, -2.0}, 0.25, 3.0, materials::concrete());
  build::round_column(scene.world, {11.0, 3.0}, 0.40, 3.0, materials::concrete());
  build::box(scene.world, {4.0, -3.0}, 0.6, 0.4, 0.0, 0.30, materials::wood());  // below the scan plane
  scene.world.set_ground_material(materials::concrete());
  scene.robot = RobotTrajectory::stationary({0.0, 0.0}, 0.0);
  PeopleBuilder people(scene, rng);
  PersonSpec spec;
  spec.body = random_body(rng);
  const double speed = rng.uniform(1.0, 1.5);
  spec.route = {{{3.0, 4.5}, speed, 0.0},
                {{13.0, 4.5}, speed, 0.0},
                {{13.0, -4.5}, speed, 0.0},
                {{3.0, -4.5}, speed, 0.0}};
  people.add(spec);
  return scene;
}

void gym_hall(Scene& scene) {
  // A 30 x 20 m sports hall with square pillars set into the long walls.
  build::room(scene.world, Box2{{-3.0, -10.0}, {27.0, 10.0}}, 8.0, materials::painted_wall());
  for (const double x : {3.0, 10.5, 18.0, 25.5}) {
    build::square_column(scene.world, {x, 9.7}, 0.6, 0.0, 8.0, materials::concrete());
    build::square_column(scene.world, {x, -9.7}, 0.6, 0.0, 8.0, materials::concrete());
  }
  // Low gym benches along the walls: under the scan plane unless the robot pitches.
  build::box(scene.world, {8.0, 9.1}, 3.5, 0.3, 0.0, 0.32, materials::wood());
  build::box(scene.world, {16.0, -9.1}, 3.5, 0.3, 0.0, 0.32, materials::wood());
  scene.world.set_ground_material(materials::gym_floor());
}

Scene gym_static(std::uint64_t seed) {
  Rng rng(seed);
  Scene scene;
  gym_hall(scene);
  scene.robot = RobotTrajectory::stationary({0.0, 0.0}, 0.0);
  scene.attitude.mount_pitch_rad = rng.uniform(-0.5, 0.5) * deg;
  // Six people take turns, each entering from a side, weaving through the area in front of the
  // robot and leaving on the other side (Table 3: six persons in the static set).
  PeopleBuilder people(scene, rng);
  std::vector<PersonSpec> specs;
  for (int k = 0; k < 6; ++k) {
    PersonSpec spec;
    spec.body = random_body(rng);
    spec.loop = false;
    const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
    const double speed = rng.uniform(0.9, 1.5);
    spec.route.push_back({{rng.uniform(3.0, 12.0), 8.5 * side}, speed, 0.0});
    const int turns = rng.uniform_int(3, 6);
    for (int i = 0; i < turns; ++i)
      spec.route.push_back({random_point(rng, Box2{{2.0, -6.5}, {16.0, 6.5}}), speed * rng.uniform(0.9, 1.1),
                            rng.bernoulli(0.25) ? rng.uniform(1.0, 4.0) : 0.0});
    spec.route.push_back({{rng.uniform(3.0, 12.0), -8.5 * side}, speed, 0.0});
    specs.push_back(spec);
  }
  double start = 0.0;
  std::vector<double> starts;
  for (const PersonSpec& spec : specs) {
    starts.push_back(start);
    start += Person(0, 1, spec).route_duration_s() + 2.0;
  }
  for (std::size_t k = 0; k < specs.size(); ++k) {
    specs[k].presence_period_s = start;
    specs[k].window_start_s = starts[k];
    people.add(specs[k]);
  }
  return scene;
}

Scene gym_moving(std::uint64_t seed) {
  Rng rng(seed);
  Scene scene;
  gym_hall(scene);
  DriveLimits limits;
  limits.cruise_speed_mps = rng.uniform(0.25, 0.50);
  limits.acceleration_mps2 = 0.3;
  limits.turn_rate_rps = 0.5;
  scene.robot = RobotTrajectory::loop({{0.0, -4.0}, {18.0, -4.0}, {18.0, 4.0}, {0.0, 4.0}}, limits);
  scene.attitude.mount_pitch_rad = rng.uniform(-0.5, 0.5) * deg;
  scene.attitude.vibration = vibration(1.0);
  scene.attitude.bumps_per_metre = 0.05;
  scene.attitude.bump_amplitude_rad = 0.4 * deg;
  PeopleBuilder people(scene, rng);
  const Box2 area{{-1.0, -8.0}, {25.0, 8.0}};
  const int walkers = rng.uniform_int(4, 7);
  for (int i = 0; i < walkers; ++i) people.walker(area, rng.uniform_int(4, 7));
  people.pair(area, 5);
  const int standers = rng.uniform_int(1, 3);
  for (int i = 0; i < standers; ++i)
    people.stander(random_point(rng, Box2{{4.0, -7.0}, {24.0, 7.0}}),
                   rng.uniform(-std::numbers::pi, std::numbers::pi));
  return scene;
}

Scene outdoor_moving(std::uint64_t seed) {
  Rng rng(seed);
  Scene scene;
  World& w = scene.world;
  // North: a brick facade with a glazed shop front (the room behind it is seen through the glass).
  const std::vector<Vec2> north{{-10.0, 22.0}, {10.0, 22.0}, {10.0, 20.0}};
  const std::vector<Vec2> north_east{{25.0, 20.0}, {25.0, 22.0}, {60.0, 22.0}};
  build::wall(w, north, 12.0, materials::brick());
  build::wall(w, north_east, 12.0, materials::brick());
  build::glass_pane(w, {10.0, 20.0}, {25.0, 20.0}, 3.0);
  build::wall(w, std::vector<Vec2>{{10.0, 26.0}, {25.0, 26.0}}, 3.0, materials::painted_wall());
  // South: a concrete building with an arcade of round columns.
  build::wall(w, std::vector<Vec2>{{-10.0, -24.0}, {60.0, -24.0}}, 10.0, materials::concrete());
  for (double x = -5.0; x <= 55.0; x += 5.0)
    build::round_column(w, {x, -21.0}, 0.3, 4.0, materials::concrete());
  // Trees, lamp posts, benches and bins along the north walkway; bushes between them and the facade.
  for (double x = 0.0; x <= 56.0; x += 7.0)
    build::tree(w, {x + rng.uniform(-0.8, 0.8), 12.0 + rng.uniform(-0.5, 0.5)}, rng.uniform(0.12, 0.25),
                rng.uniform(1.5, 2.5), rng.uniform(2.0, 2.8), rng.uniform(5.0, 9.0));
  for (int i = 0; i < 9; ++i)
    build::bush(w, {rng.uniform(-5.0, 55.0), rng.uniform(14.5, 17.5)}, rng.uniform(0.5, 1.3),
                rng.uniform(0.4, 1.3), rng.next_u64());
  for (double x = -4.0; x <= 56.0; x += 12.0) build::pole(w, {x, 10.0}, 0.06, 5.0);
  for (int i = 0; i < 4; ++i) build::pole(w, random_point(rng, Box2{{-5.0, -11.0}, {55.0, 9.0}}), 0.04, 2.5);
  for (int i = 0; i < 4; ++i) build::bench(w, {3.5 + 14.0 * i + rng.uniform(-1.0, 1.0), 11.0}, 0.0);
  for (int i = 0; i < 3; ++i) build::bin(w, {rng.uniform(-5.0, 55.0), 10.5});
  // South: a row of parked cars, some bays empty.
  for (double x = 2.0; x <= 48.0; x += 5.2)
    if (rng.bernoulli(0.7)) build::car(w, {x, -14.0 + rng.uniform(-0.2, 0.2)}, rng.uniform(-0.05, 0.05));
  w.set_ground_material(materials::asphalt());

  DriveLimits limits;
  limits.cruise_speed_mps = rng.uniform(0.50, 0.75);
  limits.acceleration_mps2 = 0.5;
  limits.turn_rate_rps = 0.6;
  scene.robot = RobotTrajectory::loop({{0.0, -3.0}, {40.0, -3.0}, {40.0, 3.0}, {0.0, 3.0}}, limits);
  scene.attitude.mount_pitch_rad = rng.uniform(-1.0, 1.0) * deg;
  scene.attitude.vibration = vibration(2.0);
  scene.attitude.bumps_per_metre = 0.3;
  scene.attitude.bump_amplitude_rad = 1.5 * deg;
  scene.attitude.pitch_per_acceleration = 0.04;

  PeopleBuilder people(scene, rng);
  const Box2 area{{-5.0, -10.0}, {55.0, 9.0}};
  const int walkers = rng.uniform_int(7, 10);
  for (int i = 0; i < walkers; ++i) people.walker(area, rng.uniform_int(3, 6));
  people.pair(area, 4);
  const int standers = rng.uniform_int(1, 3);
  for (int i = 0; i < standers; ++i)
    people.stander(random_point(rng, area), rng.uniform(-std::numbers::pi, std::numbers::pi));
  return scene;
}

}  // namespace

std::string_view to_string(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::walls_and_cylinders:
      return "walls_and_cylinders";
    case ScenarioKind::gym_static:
      return "gym_static";
    case ScenarioKind::gym_moving:
      return "gym_moving";
    case ScenarioKind::outdoor_moving:
      return "outdoor_moving";
  }
  return "unknown";
}

std::string_view title(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::walls_and_cylinders:
      return "Walls and cylinders";
    case ScenarioKind::gym_static:
      return "Gymnasium, static robot";
    case ScenarioKind::gym_moving:
      return "Gymnasium, moving robot";
    case ScenarioKind::outdoor_moving:
      return "Outdoors, moving robot";
  }
  return "unknown";
}

std::string scene_title(std::string_view scene) {
  const auto kind = scenario_from_string(scene);
  return kind ? std::string(title(*kind)) : std::string(scene);
}

std::optional<ScenarioKind> scenario_from_string(std::string_view name) {
  for (const auto kind : {ScenarioKind::walls_and_cylinders, ScenarioKind::gym_static,
                          ScenarioKind::gym_moving, ScenarioKind::outdoor_moving})
    if (name == to_string(kind)) return kind;
  return std::nullopt;
}

Scene make_scenario(ScenarioKind kind, std::uint64_t seed) {
  switch (kind) {
    case ScenarioKind::walls_and_cylinders:
      return walls_and_cylinders(seed);
    case ScenarioKind::gym_static:
      return gym_static(seed);
    case ScenarioKind::gym_moving:
      return gym_moving(seed);
    case ScenarioKind::outdoor_moving:
      return outdoor_moving(seed);
  }
  throw std::invalid_argument("make_scenario: unknown scenario kind " +
                              std::to_string(static_cast<int>(kind)));
}

}  // namespace ugvwatch::sim
