#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "ugvwatch/laser/cutout.hpp"

using namespace ugvwatch;
using namespace ugvwatch::laser;

namespace {

// A scanner of `steps_per_turn` steps over +-135 deg looking at a wall 3 m away across the whole
// field (a circle, so every reading is 3 m) with a post of 0.2 m at bearing `post_deg`, 2.8 m away.
Scan scene(int steps_per_turn, double post_deg) {
  Scan s;
  s.geometry.angle_increment_rad = 2.0 * std::numbers::pi / steps_per_turn;
  const int half = static_cast<int>(std::lround(0.75 * std::numbers::pi / s.geometry.angle_increment_rad));
  s.geometry.angle_of_step0_rad = -half * s.geometry.angle_increment_rad;
  s.geometry.min_range_mm = 20;
  s.geometry.max_range_mm = 30000;
  const double post = post_deg * std::numbers::pi / 180.0;
  const double post_half_angle = std::atan2(0.1, 2.8);
  for (int i = 0; i <= 2 * half; ++i) {
    const double b = s.geometry.bearing_rad(static_cast<std::size_t>(i));
    s.ranges_mm.push_back(std::abs(b - post) <= post_half_angle ? 2800U : 3000U);
  }
  return s;
}

std::vector<float> window(const Scan& s, double bearing_deg, double range_m, CutoutParams p = {}) {
  std::vector<float> out(p.points);
  make_cutout(s, bearing_deg * std::numbers::pi / 180.0, range_m, p, out);
  return out;
}

}  // namespace

TEST_CASE("A cutout is the depth profile around its centre, clipped and scaled to [-1, 1]") {
  const Scan s = scene(1440, 10.0);
  const auto w = window(s, 10.0, 2.8);  // 1 m wide at 2.8 m: +-10.1 deg; the post covers +-2.0 deg
  REQUIRE(w.size() == 48);
  CHECK(w[23] == Approx(0.0F));  // the post, at the centre's range
  CHECK(w[24] == Approx(0.0F));
  CHECK(w[0] == Approx(0.4F));  // the wall 0.2 m behind, over depth 0.5
  CHECK(w[47] == Approx(0.4F));
  std::size_t on_post = 0;
  for (float v : w) on_post += v == Approx(0.0F) ? 1 : 0;
  CHECK(on_post == Approx(48.0 * 0.2 / 1.0).margin(2));  // the post's width in metres, of 1 m

  // Clipping: from 5 m away the wall lies 2 m closer, beyond depth.
  for (float v : window(s, -60.0, 5.0)) CHECK(v == -1.0F);
}

TEST_CASE("A cutout does not depend on the scanner's resolution") {
  const auto fine = window(scene(1440, 10.0), 10.0, 2.8);   // UTM-30LX-EW: 0.25 deg
  const auto coarse = window(scene(1024, 10.0), 10.0, 2.8); // 0.35 deg
  std::size_t differ = 0;
  for (std::size_t k = 0; k < fine.size(); ++k) differ += std::abs(fine[k] - coarse[k]) > 1e-4F ? 1 : 0;
  CHECK(differ <= 2);  // at most the post's edges move by one sample
}

TEST_CASE("Readings without a return, error codes and bearings outside the scan count as far") {
  Scan s = scene(1440, 10.0);
  const std::size_t centre = static_cast<std::size_t>(std::lround(
      (10.0 * std::numbers::pi / 180.0 - s.geometry.angle_of_step0_rad) / s.geometry.angle_increment_rad));
  for (std::size_t i = centre - 2; i <= centre + 2; ++i) s.ranges_mm[i] = 0;  // error code
  auto w = window(s, 10.0, 2.8);
  CHECK(w[23] == 1.0F);
  CHECK(w[24] == 1.0F);
  // Near the end of the field of view half the window looks outside the scan.
  w = window(s, 134.0, 3.0);
  CHECK(w.front() == Approx(0.0F));
  CHECK(w.back() == 1.0F);
}

TEST_CASE("Cutout parameters that cannot work are named") {
  CHECK(CutoutParams{}.problem().empty());
  CHECK_THAT((CutoutParams{0.0, 0.5, 48}.problem()), Catch::Contains("width_m"));
  CHECK_THAT((CutoutParams{1.0, -1.0, 48}.problem()), Catch::Contains("depth_m"));
  CHECK_THAT((CutoutParams{1.0, 0.5, 2}.problem()), Catch::Contains("points"));
  const Scan s = scene(1440, 0.0);
  std::vector<float> small(10);
  CHECK_THROWS_AS(make_cutout(s, 0.0, 1.0, CutoutParams{}, small), std::invalid_argument);
}
