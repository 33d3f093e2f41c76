#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <random>

#include "ugvwatch/vision/projection.hpp"
#include "vision/paper_frame.hpp"

using namespace ugvwatch;
using namespace ugvwatch::vision;

namespace {

laser::Cluster cluster_at(double x, double y) {
  return laser::make_cluster({0, 1, 2}, {{x - 0.01, y - 0.1}, {x, y}, {x - 0.01, y + 0.1}});
}

}  // namespace

TEST_CASE("vision: projection matches cv::projectPoints with distortion to 1e-6 px", "[vision][projection]") {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    vision::CameraGeometry c;
    c.fx = 600.0 + 100.0 * unit(rng);
    c.fy = c.fx * (1.0 + 0.02 * unit(rng));
    c.cx = 376.0 + 10.0 * unit(rng);
    c.cy = 240.0 + 10.0 * unit(rng);
    c.k1 = 0.2 * unit(rng);
    c.k2 = 0.05 * unit(rng);
    c.k3 = 0.01 * unit(rng);
    c.p1 = 0.002 * unit(rng);
    c.p2 = 0.002 * unit(rng);
    // A small random rotation after the default axis permutation, and a random offset.
    const cv::Vec3d small(0.1 * unit(rng), 0.1 * unit(rng), 0.1 * unit(rng));
    cv::Matx33d tilt;
    cv::Rodrigues(small, tilt);
    const cv::Matx33d base(0, -1, 0, 0, 0, -1, 1, 0, 0);
    const cv::Matx33d r = tilt * base;
    for (int i = 0; i < 9; ++i) c.rotation[i] = r.val[i];
    c.translation = {0.05 * unit(rng), -0.1 + 0.05 * unit(rng), 0.05 * unit(rng)};
    const CameraModel camera(c, testing::kPaperFrameSize);

    std::vector<cv::Point3d> points;
    for (int i = 0; i < 200; ++i) {
      // Laser-frame points in front of the camera, spread over its field of view.
      const double x = 1.0 + 20.0 * (0.5 + 0.5 * unit(rng));
      points.emplace_back(x, 0.45 * x * unit(rng), 0.3 * x * unit(rng));
    }
    cv::Vec3d rvec;
    cv::Rodrigues(r, rvec);
    const cv::Matx33d k(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
    const std::vector<double> dist{c.k1, c.k2, c.p1, c.p2, c.k3};
    std::vector<cv::Point2d> expected;
    cv::projectPoints(points, rvec, cv::Vec3d(c.translation[0], c.translation[1], c.translation[2]), k, dist,
                      expected);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto got = camera.project({points[i].x, points[i].y, points[i].z});
      REQUIRE(got.has_value());
      REQUIRE(std::abs(got->x - expected[i].x) < 1e-6);
      REQUIRE(std::abs(got->y - expected[i].y) < 1e-6);
    }
  }
}

TEST_CASE("vision: default calibration projects a point ahead to the principal point row offset",
          "[vision][projection]") {
  const CameraModel camera(vision::CameraGeometry{}, testing::kPaperFrameSize);
  // (8, 0, 0) in the laser frame is (0, -0.10, 8) in the camera frame: 0.10 m above the axis.
  const auto p = camera.project({8.0, 0.0, 0.0});
  REQUIRE(p.has_value());
  CHECK(p->x == Approx(376.0).margin(1e-9));
  CHECK(p->y == Approx(240.0 - 664.6 * 0.10 / 8.0).margin(1e-9));
  // To the left (+y) is to the image left.
  CHECK(camera.project({8.0, 1.0, 0.0})->x < 376.0);
}

TEST_CASE("vision: clusters behind the camera, outside the image or too far are not seen",
          "[vision][projection]") {
  const CameraModel camera(vision::CameraGeometry{}, testing::kPaperFrameSize);
  const ProjectionLimits limits;  // 1.75 m person, 15.63 m
  CHECK(project_cluster(camera, cluster_at(8.0, 0.0), limits).visibility == Visibility::seen);
  CHECK(project_cluster(camera, cluster_at(-5.0, 0.0), limits).visibility == Visibility::behind_camera);
  CHECK(project_cluster(camera, cluster_at(0.0, 3.0), limits).visibility == Visibility::behind_camera);
  // 50 degrees to the left: outside the 59 degree field of view.
  CHECK(project_cluster(camera, cluster_at(5.0, 6.0), limits).visibility == Visibility::outside_image);
  CHECK(project_cluster(camera, cluster_at(20.0, 0.0), limits).visibility == Visibility::too_far);
  CHECK(project_cluster(camera, cluster_at(15.5, 0.0), limits).visibility == Visibility::seen);
}

TEST_CASE("vision: cluster projection gives ground and head rows of a level camera", "[vision][projection]") {
  const CameraModel camera(vision::CameraGeometry{}, testing::kPaperFrameSize);
  const auto p = project_cluster(camera, cluster_at(8.0, 0.0), ProjectionLimits{});
  REQUIRE(p.seen());
  // Hand computation: the centroid is at x = 7.99333 (mean of 7.99, 8.00, 7.99); the ground is 0.70 m
  // below the laser, 0.60 m below the camera; the head 1.05 m above the laser, 1.15 m above the camera.
  const double z = (7.99 + 8.0 + 7.99) / 3.0;
  CHECK(p.depth_m == Approx(z));
  CHECK(p.ground.y == Approx(240.0 + 664.6 * 0.60 / z));
  CHECK(p.top.y == Approx(240.0 - 664.6 * 1.15 / z));
  CHECK(p.first.x > p.last.x);  // the first point is to the right (lower bearing)
}

TEST_CASE("vision: a calibration that is not a camera is refused with the field named",
          "[vision][projection]") {
  vision::CameraGeometry c;
  c.fx = 0.0;
  CHECK_THROWS_WITH(CameraModel(c, testing::kPaperFrameSize), Catch::Contains("fx"));
  c = {};
  c.rotation[0] = 2.0;
  CHECK_THROWS_WITH(CameraModel(c, testing::kPaperFrameSize), Catch::Contains("rotation"));
  c = {};
  c.k1 = std::nan("");
  CHECK_THROWS_WITH(CameraModel(c, testing::kPaperFrameSize), Catch::Contains("k1"));
}
