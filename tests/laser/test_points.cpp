#include <catch2/catch.hpp>
#include <cmath>

#include "scene.hpp"
#include "ugvwatch/laser/cluster.hpp"
#include "ugvwatch/laser/points.hpp"

using namespace ugvwatch;
using namespace ugvwatch::laser;
using Catch::Matchers::Contains;

TEST_CASE("laser: points are in the REP-103 frame and convert to the paper's frame", "[laser][points]") {
  const Point2 ahead_left = point_from_polar(2.0, 30.0 * ugvwatch::laser::testing::kDeg);
  CHECK(ahead_left.x == Approx(2.0 * std::sqrt(3.0) / 2.0));
  CHECK(ahead_left.y == Approx(1.0));
  // Paper: x = rho sin(phi), z = rho cos(phi).
  const PaperPoint paper = to_paper_frame(ahead_left);
  CHECK(paper.x == Approx(2.0 * std::sin(30.0 * ugvwatch::laser::testing::kDeg)));
  CHECK(paper.z == Approx(2.0 * std::cos(30.0 * ugvwatch::laser::testing::kDeg)));
  CHECK(from_paper_frame(paper) == ahead_left);
}

TEST_CASE("laser: only valid readings become points, with the scan's bearings", "[laser][points]") {
  Scan scan;
  scan.geometry = ugvwatch::laser::testing::utm_geometry();
  scan.ranges_mm = {1000, 5, 2000, 31000, 22, 23, 30000};  // 5, 22: error codes; 31000 > DMAX
  const auto points = scan_points(scan);
  REQUIRE(points.size() == 4);
  const std::size_t expected_index[] = {0, 2, 5, 6};
  const double expected_range[] = {1.0, 2.0, 0.023, 30.0};
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::size_t i = expected_index[k];
    CHECK(points[k].index == i);
    CHECK(points[k].range_m == Approx(expected_range[k]));
    const double phi = -135.0 * ugvwatch::laser::testing::kDeg +
                       static_cast<double>(i) * 0.25 * ugvwatch::laser::testing::kDeg;
    CHECK(points[k].bearing_rad == Approx(phi));
    CHECK(points[k].point.x == Approx(expected_range[k] * std::cos(phi)));
    CHECK(points[k].point.y == Approx(expected_range[k] * std::sin(phi)));
  }
}

TEST_CASE("laser: the projector follows a change of geometry", "[laser][points]") {
  Scan scan;
  scan.geometry = ugvwatch::laser::testing::utm_geometry();
  scan.ranges_mm.assign(1081, 1000);
  ScanProjector projector;
  std::vector<ScanPoint> points;
  projector.project(scan, points);
  CHECK(points[540].point.x == Approx(1.0));
  scan.geometry.angle_of_step0_rad +=
      90.0 * ugvwatch::laser::testing::kDeg;  // the same sensor mounted rotated
  projector.project(scan, points);
  CHECK(points[540].point.x == Approx(0.0).margin(1e-12));
  CHECK(points[540].point.y == Approx(1.0));
}

TEST_CASE("laser: a geometry that cannot place readings is an error naming the field", "[laser][points]") {
  Scan scan;
  scan.geometry = ugvwatch::laser::testing::utm_geometry();
  scan.ranges_mm = {1000};
  scan.geometry.angle_increment_rad = 0.0;
  CHECK_THROWS_WITH(scan_points(scan), Contains("angle_increment_rad"));
  scan.geometry = ugvwatch::laser::testing::utm_geometry();
  scan.geometry.max_range_mm = 0;
  CHECK_THROWS_WITH(scan_points(scan), Contains("max_range_mm"));
  scan.geometry.max_range_mm = 10;
  CHECK_THROWS_WITH(scan_points(scan), Contains("min_range_mm"));
}

TEST_CASE("laser: a cluster summarises its points", "[laser][cluster]") {
  const Cluster c = make_cluster({4, 5, 7}, {{1.0, 1.0}, {2.0, 1.0}, {3.0, 4.0}});
  CHECK(c.centroid.x == Approx(2.0));
  CHECK(c.centroid.y == Approx(2.0));
  CHECK(c.first == Point2{1.0, 1.0});
  CHECK(c.last == Point2{3.0, 4.0});
  CHECK(c.range_m == Approx(std::sqrt(8.0)));
  CHECK(c.bearing_rad == Approx(45.0 * ugvwatch::laser::testing::kDeg));
  CHECK_THROWS_WITH(make_cluster({1}, {}), Contains("1 indices but 0 points"));
}
