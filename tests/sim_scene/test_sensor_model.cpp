#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "scene_fixtures.hpp"

using namespace ugvwatch::sim;
using namespace ugvwatch::sim::testing;

namespace {

// The data sheet's accuracy (+-30 mm to 10 m, +-50 mm to 30 m) read as 3-sigma bounds, blended
// linearly between 10 m and 30 m.
double spec_sigma(double r) {
  const double near = 0.030 / 3.0;
  const double far = 0.050 / 3.0;
  if (r <= 10.0) return near;
  if (r >= 30.0) return far;
  return near + (r - 10.0) / 20.0 * (far - near);
}

struct Stats {
  double mean = 0.0;
  double sd = 0.0;
};

Stats range_statistics(double wall_distance, int scans) {
  Scene scene = empty_scene();
  add_front_wall(scene, wall_distance);
  SceneSimulator sim(std::move(scene), 2024);
  const std::size_t front = beam_index(sim.geometry(), 0.0);
  std::vector<double> samples;
  for (int k = 0; k < scans; ++k) {
    const SimulatedScan s = sim.next_scan();
    REQUIRE(s.beams[front].kind == ReturnKind::object);
    samples.push_back(range_m(s, front));
  }
  Stats st;
  for (const double x : samples) st.mean += x;
  st.mean /= static_cast<double>(samples.size());
  for (const double x : samples) st.sd += (x - st.mean) * (x - st.mean);
  st.sd = std::sqrt(st.sd / static_cast<double>(samples.size() - 1));
  return st;
}

}  // namespace

TEST_CASE("sim_scene: the UTM-30LX-EW geometry", "[sim][sensor]") {
  const ugvwatch::ScanGeometry g = utm30lx_geometry();
  CHECK(g.bearing_rad(0) == Approx(-135.0 * deg));
  CHECK(g.bearing_rad(540) == Approx(0.0).margin(1e-12));
  CHECK(g.bearing_rad(1080) == Approx(135.0 * deg));
  CHECK(g.min_range_mm == 23);
  CHECK(g.max_range_mm == 60000);
  CHECK(g.scan_period_ns == 25'000'000);
}

TEST_CASE("sim_scene: beams are measured at their own time in the sweep", "[sim][sensor]") {
  const ugvwatch::ScanGeometry g = utm30lx_geometry();
  // 1440 steps per 25 ms revolution: 17.36 us per step.
  CHECK(beam_time_offset_ns(g, g.bearing_rad(0)) == 0);
  CHECK(beam_time_offset_ns(g, g.bearing_rad(540)) == 9'375'000);
  CHECK(beam_time_offset_ns(g, g.bearing_rad(1080)) == 18'750'000);
  Scene scene = empty_scene();
  add_front_wall(scene, 5.0);
  SceneSimulator sim(std::move(scene), 1);
  const SimulatedScan s = sim.scan_at(1'000'000'000);
  CHECK(s.beams[0].time_ns == 1'000'000'000);
  CHECK(s.beams[1080].time_ns == 1'018'750'000);
}

TEST_CASE("sim_scene: a wall at 5 m is measured with the near-range noise", "[sim][sensor]") {
  constexpr int scans = 3000;
  const Stats st = range_statistics(5.0, scans);
  const double sigma = spec_sigma(5.0);
  CHECK(std::abs(st.mean - 5.0) < 4.0 * sigma / std::sqrt(scans) + 0.0005);  // + half a mm of rounding
  // The sample sd of n normals has a relative standard error of 1/sqrt(2(n-1)) (2.5 % here).
  CHECK(st.sd == Approx(sigma).epsilon(0.08));
}

TEST_CASE("sim_scene: a wall at 20 m is measured with the blended far-range noise", "[sim][sensor]") {
  constexpr int scans = 3000;
  const Stats st = range_statistics(20.0, scans);
  const double sigma = spec_sigma(20.0);
  CHECK(std::abs(st.mean - 20.0) < 4.0 * sigma / std::sqrt(scans) + 0.0005);
  CHECK(st.sd == Approx(sigma).epsilon(0.08));
  CHECK(sigma > spec_sigma(5.0));
}

TEST_CASE("sim_scene: nothing within the maximum range gives SCIP error code 1", "[sim][sensor]") {
  Scene scene = empty_scene();
  add_front_wall(scene, 70.0, 500.0);  // beyond DMAX (60 m)
  SceneSimulator sim(std::move(scene), 3);
  const SimulatedScan s = sim.next_scan();
  for (std::size_t i = 0; i < s.beams.size(); ++i) {
    REQUIRE(s.scan.ranges_mm[i] == scip_error::no_object_in_range);
    REQUIRE(s.beams[i].kind == ReturnKind::no_echo);
    REQUIRE_FALSE(s.scan.valid_reading(i));
  }
}

TEST_CASE("sim_scene: a dark surface beyond its reach gives no echo, a bright one at the same range does",
          "[sim][sensor]") {
  // Reach = 30 m * sqrt(reflectivity / 0.1) head-on: 15 m for reflectivity 0.025, 60 m (DMAX) for 0.4.
  for (const double reflectivity : {0.025, 0.4}) {
    Scene scene = empty_scene();
    add_front_wall(scene, 25.0, 1.0, reliable(reflectivity));
    SceneSimulator sim(std::move(scene), 4);
    const SimulatedScan s = sim.next_scan();
    const std::size_t front = beam_index(sim.geometry(), 0.0);
    if (reflectivity < 0.1) {
      CHECK(s.scan.ranges_mm[front] == scip_error::no_object_in_range);
      CHECK(s.beams[front].kind == ReturnKind::dropout);
      CHECK(s.beams[front].true_range_m == Approx(25.0));
    } else {
      CHECK(s.beams[front].kind == ReturnKind::object);
      CHECK(range_m(s, front) == Approx(25.0).margin(0.1));
    }
  }
}

TEST_CASE("sim_scene: a material's dropouts use its own error code at about its probability",
          "[sim][sensor]") {
  Scene scene = empty_scene();
  const Material flaky{"flaky", 0.6, 0.3, 0.0, scip_error::measurement_error};
  add_front_wall(scene, 6.0, 2.0, flaky);
  SceneSimulator sim(std::move(scene), 5);
  const std::size_t front = beam_index(sim.geometry(), 0.0);
  int dropped = 0;
  int total = 0;
  for (int k = 0; k < 50; ++k) {
    const SimulatedScan s = sim.next_scan();
    for (std::size_t i = front - 20; i <= front + 20; ++i, ++total) {
      if (s.beams[i].kind != ReturnKind::dropout) continue;
      ++dropped;
      REQUIRE(s.scan.ranges_mm[i] == scip_error::measurement_error);
    }
  }
  const double p = static_cast<double>(dropped) / total;
  CHECK(p == Approx(0.3).margin(4.0 * std::sqrt(0.3 * 0.7 / total)));
}

TEST_CASE("sim_scene: an object nearer than DMIN gives error code 4", "[sim][sensor]") {
  Scene scene = empty_scene();
  add_front_wall(scene, 0.015, 0.005);  // 15 mm in front of the window, 10 mm wide
  SceneSimulator sim(std::move(scene), 6);
  const SimulatedScan s = sim.next_scan();
  const std::size_t front = beam_index(sim.geometry(), 0.0);
  CHECK(s.scan.ranges_mm[front] == scip_error::too_near);
  CHECK(s.beams[front].kind == ReturnKind::too_near);
}

TEST_CASE("sim_scene: intensities grow with reflectivity and fall with range", "[sim][sensor]") {
  auto front_intensity = [](double distance, double reflectivity) {
    Scene scene = empty_scene();
    add_front_wall(scene, distance, 2.0, reliable(reflectivity));
    scene.sensor.intensity_noise_fraction = 0.0;
    SceneSimulator sim(std::move(scene), 7);
    const SimulatedScan s = sim.next_scan();
    return s.scan.intensities[beam_index(sim.geometry(), 0.0)];
  };
  CHECK(front_intensity(5.0, 0.8) > front_intensity(5.0, 0.2));
  CHECK(front_intensity(4.0, 0.5) > front_intensity(12.0, 0.5));
}

TEST_CASE("sim_scene: bad sensor parameters are rejected by name", "[sim][sensor]") {
  SensorModelParams p;
  p.mixed_pixel_probability = 1.5;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("mixed_pixel_probability"));
  p = {};
  p.footprint_samples = 1;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("footprint_samples"));
  Scene scene = empty_scene();
  scene.sensor.mount_height_m = -1.0;
  CHECK_THROWS_WITH(SceneSimulator(std::move(scene), 1), Catch::Contains("mount_height_m"));
  CHECK_THROWS_WITH(validate(Material{"odd", 1.2, 0.0, 0.0, 1}), Catch::Contains("reflectivity"));
  CHECK_THROWS_WITH(validate(Material{"odd", 0.5, 0.0, 0.0, 30}), Catch::Contains("dropout_code"));
}
