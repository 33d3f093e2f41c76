#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "scene.hpp"
#include "ugvwatch/laser/segmentation.hpp"

using namespace ugvwatch;
using namespace ugvwatch::laser;
using namespace ugvwatch::laser::testing;
using Catch::Matchers::Contains;

namespace {

std::vector<std::size_t> sorted_union(std::vector<std::size_t> a, const std::vector<std::size_t>& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  return a;
}

const Cluster* cluster_containing(const std::vector<Cluster>& clusters, std::size_t index) {
  for (const auto& c : clusters) {
    if (std::find(c.indices.begin(), c.indices.end(), index) != c.indices.end()) return &c;
  }
  return nullptr;
}

}  // namespace

TEST_CASE("laser: two legs 0.2 m apart at 3 m in front of a wall make one cluster", "[laser][segmentation]") {
  for (const auto& [geometry, count] :
       {std::pair{utm_geometry(), kUtmReadings}, std::pair{coarse_geometry(), kCoarseReadings}}) {
    INFO("angle increment " << geometry.angle_increment_rad);
    Scene scene;
    const auto [left_leg, right_leg] = add_person(scene, 3.0, 10.0 * kDeg, 0.2);
    const int wall = scene.add(Wall{5.0, -4.0, 5.0, 4.0});  // short enough to be seen densely
    const auto cast = scene.cast(geometry, count);
    const auto leg_a = beams_hitting(cast.hit, left_leg);
    const auto leg_b = beams_hitting(cast.hit, right_leg);
    REQUIRE(leg_a.size() >= 3);
    REQUIRE(leg_b.size() >= 3);
    // The wall shows between the legs, so the legs are not neighbouring segments: merging has to
    // look past the wall piece between them.
    const auto& first_leg = leg_a.front() < leg_b.front() ? leg_a : leg_b;
    const auto& second_leg = leg_a.front() < leg_b.front() ? leg_b : leg_a;
    REQUIRE(std::count(cast.hit.begin() + static_cast<std::ptrdiff_t>(first_leg.back() + 1),
                       cast.hit.begin() + static_cast<std::ptrdiff_t>(second_leg.front()), wall) >= 3);

    Segmenter segmenter;
    const auto clusters = segmenter.segment(cast.scan);
    REQUIRE(clusters.size() == 2);  // the person and the wall (its pieces merge across the shadows)
    const Cluster* person = cluster_containing(clusters, leg_a.front());
    REQUIRE(person != nullptr);
    CHECK(person->indices == sorted_union(leg_a, leg_b));
    const Cluster* wall_cluster = cluster_containing(clusters, beams_hitting(cast.hit, wall).front());
    REQUIRE(wall_cluster != nullptr);
    CHECK(wall_cluster->indices == beams_hitting(cast.hit, wall));
    CHECK(person->range_m == Approx(3.0).margin(0.1));
    CHECK(person->bearing_rad == Approx(10.0 * kDeg).margin(0.5 * kDeg));
  }
}

TEST_CASE("laser: legs with no echo between them are one cluster", "[laser][segmentation]") {
  Scene scene;
  const auto [a, b] = add_person(scene, 3.0, -20.0 * kDeg, 0.2);
  const auto cast = scene.cast();
  const auto clusters = Segmenter{}.segment(cast.scan);
  REQUIRE(clusters.size() == 1);
  CHECK(clusters[0].indices == sorted_union(beams_hitting(cast.hit, a), beams_hitting(cast.hit, b)));
}

TEST_CASE("laser: legs farther apart than T_delta are two clusters", "[laser][segmentation]") {
  Scene scene;
  const auto [a, b] = add_person(scene, 3.0, 0.0, 0.45);
  const auto cast = scene.cast();
  const auto clusters = Segmenter{}.segment(cast.scan);
  REQUIRE(clusters.size() == 2);
  CHECK(clusters[0].indices == beams_hitting(cast.hit, a));
  CHECK(clusters[1].indices == beams_hitting(cast.hit, b));
}

TEST_CASE("laser: merge distance and maximum range are their own settings", "[laser][segmentation]") {
  Scene scene;
  const auto [a, b] = add_person(scene, 3.0, 0.0, 0.2);
  const int wall = scene.add(Wall{5.0, -3.0, 5.0, 3.0});  // seen between the legs
  const auto cast = scene.cast();
  const auto leg_a = beams_hitting(cast.hit, a);
  const auto leg_b = beams_hitting(cast.hit, b);
  const auto wall_beams = beams_hitting(cast.hit, wall);

  const auto defaults = Segmenter{}.segment(cast.scan);
  REQUIRE(defaults.size() == 2);
  CHECK(defaults[0].indices == wall_beams);  // the wall starts at a lower bearing
  CHECK(defaults[1].indices == sorted_union(leg_a, leg_b));

  SegmentationParams no_merge;
  no_merge.merge_distance_m = 0.1;  // below the 0.2 m between the legs
  const auto separate = Segmenter{no_merge}.segment(cast.scan);
  const auto has = [](const std::vector<Cluster>& cs, const std::vector<std::size_t>& indices) {
    return std::any_of(cs.begin(), cs.end(), [&](const Cluster& c) { return c.indices == indices; });
  };
  CHECK(has(separate, leg_a));
  CHECK(has(separate, leg_b));

  SegmentationParams near_only;
  near_only.max_range_m = 4.5;  // the wall is 5 m away
  const auto near = Segmenter{near_only}.segment(cast.scan);
  REQUIRE(near.size() == 1);
  CHECK(near[0].indices == sorted_union(leg_a, leg_b));
}

TEST_CASE("laser: a mixed pixel at a wall edge is removed and makes no phantom", "[laser][segmentation]") {
  Scene scene;
  const int near_wall = scene.add(Wall{3.0, -6.0, 3.0, 0.005});  // hides the far wall to the right
  const int far_wall = scene.add(Wall{6.0, -10.0, 6.0, 8.0});
  auto cast = scene.cast();
  const auto near = beams_hitting(cast.hit, near_wall);
  const std::size_t edge = near.back() + 1;
  REQUIRE(cast.hit[edge] == far_wall);
  // The beam that grazed the edge returns a range between the two surfaces, 0.25 m behind the edge:
  // close enough to join the near wall if it were kept.
  cast.scan.ranges_mm[edge] = 3250;

  Segmenter segmenter;
  const auto clusters = segmenter.segment(cast.scan);
  CHECK(std::vector<std::size_t>(segmenter.removed_mixed_pixels().begin(),
                                 segmenter.removed_mixed_pixels().end()) == std::vector<std::size_t>{edge});
  CHECK(cluster_containing(clusters, edge) == nullptr);
  REQUIRE(clusters.size() == 2);
  REQUIRE(cluster_containing(clusters, near.front()) != nullptr);
  CHECK(cluster_containing(clusters, near.front())->indices == near);

  SECTION("without the filter the mixed pixel corrupts the near wall") {
    SegmentationParams params;
    params.remove_mixed_pixels = false;
    const auto unfiltered = Segmenter{params}.segment(cast.scan);
    REQUIRE(cluster_containing(unfiltered, edge) != nullptr);
    CHECK(cluster_containing(unfiltered, edge) == cluster_containing(unfiltered, near.front()));
  }
}

TEST_CASE("laser: the mixed-pixel filter leaves plain surfaces alone", "[laser][segmentation]") {
  Scene scene;
  scene.add(Wall{2.0, -6.0, 2.0, -0.5});  // facing the sensor
  scene.add(Wall{1.0, 0.5, 8.0, 4.0});    // oblique
  scene.add(Wall{-3.0, 1.0, -3.0, 8.0});  // behind-left, grazing near its far end
  scene.add(Circle{4.0, -0.2, 0.3});      // a pole
  add_person(scene, 6.0, -80.0 * kDeg, 0.1);
  Segmenter segmenter;
  (void)segmenter.segment(scene.cast().scan);
  CHECK(segmenter.removed_mixed_pixels().empty());
}

TEST_CASE("laser: a two-point blob is dropped, unless min_points allows it", "[laser][segmentation]") {
  const ScanGeometry g = utm_geometry();
  const double y0 = 3.0 * std::tan(g.bearing_rad(600)) - 0.003;
  const double y1 = 3.0 * std::tan(g.bearing_rad(601)) + 0.003;
  Scene scene;
  const int blob = scene.add(Wall{3.0, y0, 3.0, y1});
  const auto cast = scene.cast();
  REQUIRE(beams_hitting(cast.hit, blob) == std::vector<std::size_t>{600, 601});
  CHECK(Segmenter{}.segment(cast.scan).empty());
  SegmentationParams params;
  params.min_points = 2;
  const auto clusters = Segmenter{params}.segment(cast.scan);
  REQUIRE(clusters.size() == 1);
  CHECK(clusters[0].indices == std::vector<std::size_t>{600, 601});
}

TEST_CASE("laser: invalid readings inside an object: skipped when the gap is small, a split when large",
          "[laser][segmentation]") {
  Scene scene;
  const int wall = scene.add(Wall{3.0, -1.0, 3.0, 1.0});
  auto cast = scene.cast();
  const auto beams = beams_hitting(cast.hit, wall);
  const std::size_t mid = beams[beams.size() / 2];

  SECTION("one error code: the neighbours are 2.6 cm apart, the wall stays whole") {
    cast.scan.ranges_mm[mid] = 0;
    const auto clusters = Segmenter{}.segment(cast.scan);
    REQUIRE(clusters.size() == 1);
    auto expected = beams;
    expected.erase(std::find(expected.begin(), expected.end(), mid));
    CHECK(clusters[0].indices == expected);
  }
  SECTION("40 readings beyond DMAX: the neighbours are ~0.5 m apart, two clusters") {
    for (std::size_t i = mid; i < mid + 40; ++i) cast.scan.ranges_mm[i] = cast.scan.geometry.max_range_mm + 1;
    const auto clusters = Segmenter{}.segment(cast.scan);
    REQUIRE(clusters.size() == 2);
    CHECK(clusters[0].indices.back() == mid - 1);
    CHECK(clusters[1].indices.front() == mid + 40);
  }
  SECTION("a scan with no valid reading has no clusters") {
    std::fill(cast.scan.ranges_mm.begin(), cast.scan.ranges_mm.end(), kNoEcho);
    CHECK(Segmenter{}.segment(cast.scan).empty());
  }
}

TEST_CASE("laser: clusters are in bearing order with their summary filled in", "[laser][segmentation]") {
  Scene scene;
  scene.add(Circle{2.0, -1.0, 0.2});
  scene.add(Circle{2.0, 1.0, 0.2});
  const auto clusters = Segmenter{}.segment(scene.cast().scan);
  REQUIRE(clusters.size() == 2);
  CHECK(clusters[0].bearing_rad < clusters[1].bearing_rad);
  for (const auto& c : clusters) {
    REQUIRE(c.points.size() == c.indices.size());
    CHECK(std::is_sorted(c.indices.begin(), c.indices.end()));
    CHECK(c.first == c.points.front());
    CHECK(c.last == c.points.back());
    // The visible arc's centroid lies between its nearest point and the circle's centre, on the
    // line of sight to the centre (the arc is symmetric about it, up to one beam step).
    CHECK(c.range_m > std::sqrt(5.0) - 0.2);
    CHECK(c.range_m < std::sqrt(5.0));
    CHECK(std::abs(c.bearing_rad) == Approx(std::atan2(1.0, 2.0)).margin(0.25 * kDeg));
  }
}

TEST_CASE("laser: segmenting into the same output reuses its storage", "[laser][segmentation]") {
  Scene scene;
  add_person(scene, 3.0, 0.3, 0.1);
  scene.add(Wall{5.0, -5.0, 5.0, 5.0});
  const auto cast = scene.cast();
  Segmenter segmenter;
  std::vector<Cluster> out;
  segmenter.segment(cast.scan, out);
  const auto first = out;
  const Point2* storage = out[0].points.data();
  segmenter.segment(cast.scan, out);
  REQUIRE(out.size() == first.size());
  CHECK(out[0].points.data() == storage);
  for (std::size_t i = 0; i < out.size(); ++i) CHECK(out[i].indices == first[i].indices);
}

TEST_CASE("laser: bad segmentation parameters are rejected by name", "[laser][segmentation]") {
  SegmentationParams p;
  p.jump_distance_m = 0.0;
  CHECK_THROWS_WITH(Segmenter{p}, Contains("jump_distance_m"));
  p = {};
  p.merge_distance_m = -1.0;
  CHECK_THROWS_WITH(Segmenter{p}, Contains("merge_distance_m"));
  p = {};
  p.max_range_m = 0.0;
  CHECK_THROWS_WITH(Segmenter{p}, Contains("max_range_m"));
  p = {};
  p.min_points = 0;
  CHECK_THROWS_WITH(Segmenter{p}, Contains("min_points"));
  p = {};
  p.mixed_pixel_noise_m = std::nan("");
  CHECK_THROWS_WITH(Segmenter{p}, Contains("mixed_pixel_noise_m"));
}

TEST_CASE("laser: the vehicle mask drops the robot's own body before segmentation", "[laser][segmentation]") {
  Scene scene;
  // A strut of the robot at -130 deg, 0.5 m away (seen over -133.4..-126.6 deg), and a leg-sized
  // pole at -112 deg, 0.6 m away (-116.8..-107.2 deg).
  const int body = scene.add(Circle{0.5 * std::cos(-130.0 * kDeg), 0.5 * std::sin(-130.0 * kDeg), 0.03});
  const int pole = scene.add(Circle{0.6 * std::cos(-112.0 * kDeg), 0.6 * std::sin(-112.0 * kDeg), 0.05});
  const auto cast = scene.cast(utm_geometry(), kUtmReadings);
  const auto body_beams = beams_hitting(cast.hit, body);
  const auto pole_beams = beams_hitting(cast.hit, pole);
  REQUIRE(body_beams.size() >= 3);
  REQUIRE(pole_beams.size() >= 3);

  SegmentationParams params;
  const auto unmasked = Segmenter(params).segment(cast.scan);
  CHECK(cluster_containing(unmasked, body_beams.front()) != nullptr);

  params.vehicle_mask.push_back({-135.0 * kDeg, -125.0 * kDeg, 0.8});
  const auto masked = Segmenter(params).segment(cast.scan);
  for (const std::size_t b : body_beams) CHECK(cluster_containing(masked, b) == nullptr);
  // Outside the region's bearings the world is kept, however near.
  CHECK(cluster_containing(masked, pole_beams.front()) != nullptr);

  // A region only covers what is nearer than its range.
  params.vehicle_mask = {{-135.0 * kDeg, -125.0 * kDeg, 0.3}};
  const auto short_mask = Segmenter(params).segment(cast.scan);
  CHECK(cluster_containing(short_mask, body_beams.front()) != nullptr);

  params.vehicle_mask = {{-1.0, -2.0, 0.5}};
  CHECK_THROWS_WITH(Segmenter(params), Contains("vehicle_mask"));
}
