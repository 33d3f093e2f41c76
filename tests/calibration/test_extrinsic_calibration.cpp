// Laser-camera extrinsics recovered from synthetic board views with a known mounting: exact and
// noisy laser ranges, planes from the true poses and from rendered images, and degenerate sets.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <numbers>

#include "synthetic_views.hpp"
#include "ugvwatch/calibration/error.hpp"
#include "ugvwatch/calibration/extrinsic_calibration.hpp"

using namespace ugvwatch::calibration;

namespace {

double angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / std::numbers::pi;
}

// The UTM-30LX-EW's +-30 mm accuracy read as a 3-sigma bound (docs/simulator.md).
constexpr double utm_sigma_m = 0.010;

std::vector<PlaneView> views_from_true_planes(const testing::ExtrinsicScene& scene, double sigma_m,
                                              std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<PlaneView> views;
  for (std::size_t i = 0; i < scene.poses.size(); ++i) {
    PlaneView view;
    view.name = "view " + std::to_string(i + 1);
    view.plane = testing::true_plane(scene.poses[i]);
    for (const auto& hit :
         testing::laser_hits_on_panel(scene.laser_to_camera, scene.board, scene.poses[i], sigma_m, rng))
      view.laser_points.push_back(testing::laser_point(hit));
    views.push_back(std::move(view));
  }
  return views;
}

}  // namespace

TEST_CASE("the synthetic scene is what the tests claim", "[calibration]") {
  const auto scene = testing::extrinsic_scene();
  CHECK(scene.poses.size() >= 14);
  // The truth is a rotation and the camera sits where the mounting says.
  CHECK((scene.laser_to_camera.rotation.transpose() * scene.laser_to_camera.rotation).isIdentity(1e-12));
  const Eigen::Vector3d camera_in_laser =
      -scene.laser_to_camera.rotation.transpose() * scene.laser_to_camera.translation;
  CHECK(camera_in_laser.isApprox(Eigen::Vector3d(-0.05, 0.03, -0.12), 1e-12));
  // Every hit of every view lies on its board plane under the true extrinsics.
  std::mt19937_64 rng(1);
  for (const auto& pose : scene.poses) {
    const auto plane = testing::true_plane(pose);
    for (const auto& hit : testing::laser_hits_on_panel(scene.laser_to_camera, scene.board, pose, 0.0, rng))
      CHECK(std::abs(plane_residual(scene.laser_to_camera, plane, testing::laser_point(hit))) < 1e-9);
  }
}

TEST_CASE("exact data give the exact extrinsics, by the linear estimate and after refinement",
          "[calibration]") {
  const auto scene = testing::extrinsic_scene();
  const auto views = views_from_true_planes(scene, 0.0, 1);
  const auto linear = linear_extrinsic_estimate(views);
  REQUIRE(linear.has_value());
  CHECK(angle_deg(linear->rotation, scene.laser_to_camera.rotation) < 1e-6);
  CHECK((linear->translation - scene.laser_to_camera.translation).norm() < 1e-8);

  const auto result = calibrate_extrinsic(views);
  CHECK(angle_deg(result.extrinsics.rotation, scene.laser_to_camera.rotation) < 1e-6);
  CHECK((result.extrinsics.translation - scene.laser_to_camera.translation).norm() < 1e-8);
  CHECK(result.rms_mm < 1e-6);
  CHECK(result.start == "linear");
  CHECK(result.warnings.empty());
  const Eigen::Matrix3d from_vector =
      Eigen::AngleAxisd(result.rotation_vector.norm(), result.rotation_vector.normalized())
          .toRotationMatrix();
  CHECK(angle_deg(from_vector, result.extrinsics.rotation) < 1e-9);
}

TEST_CASE("UTM-30LX-EW range noise: rotation within 0.5 deg, translation within 20 mm", "[calibration]") {
  const auto scene = testing::extrinsic_scene();
  for (const std::uint64_t seed : {11u, 12u, 13u, 14u, 15u}) {
    INFO("seed " << seed);
    const auto views = views_from_true_planes(scene, utm_sigma_m, seed);
    const auto result = calibrate_extrinsic(views);
    const double rotation_error = angle_deg(result.extrinsics.rotation, scene.laser_to_camera.rotation);
    const Eigen::Vector3d translation_error =
        result.extrinsics.translation - scene.laser_to_camera.translation;
    INFO("rotation error " << rotation_error << " deg, translation error "
                           << 1000.0 * translation_error.norm() << " mm, rms " << result.rms_mm << " mm");
    CHECK(rotation_error < 0.5);
    CHECK(translation_error.norm() < 0.020);
    // The residual is the range noise seen along the board normals: no more than the noise itself.
    CHECK(result.rms_mm < 1000.0 * utm_sigma_m);
    CHECK(result.rms_mm > 0.5 * 1000.0 * utm_sigma_m);
    REQUIRE(result.views.size() == views.size());
    for (std::size_t i = 0; i < views.size(); ++i) {
      CHECK(result.views[i].points == views[i].laser_points.size());
      CHECK(result.views[i].name == views[i].name);
    }
    // The stated 1-sigma uncertainties account for the actual error (4 sigma per component).
    for (int axis = 0; axis < 3; ++axis) {
      CHECK(std::abs(translation_error(axis)) * 1000.0 < 4.0 * result.translation_sigma_mm(axis));
      CHECK(result.translation_sigma_mm(axis) < 20.0);
      CHECK(result.rotation_sigma_deg(axis) < 0.5);
    }
    CHECK(result.condition_number >= 1.0);
    CHECK(result.normal_spread_deg > 5.0);
  }
}

TEST_CASE("pessimistic noise, +-30 mm as 1 sigma: rotation within 1 deg, translation within 30 mm",
          "[calibration]") {
  const auto scene = testing::extrinsic_scene();
  for (const std::uint64_t seed : {21u, 22u, 23u, 24u, 25u}) {
    INFO("seed " << seed);
    const auto result = calibrate_extrinsic(views_from_true_planes(scene, 3.0 * utm_sigma_m, seed));
    CHECK(angle_deg(result.extrinsics.rotation, scene.laser_to_camera.rotation) < 1.0);
    CHECK((result.extrinsics.translation - scene.laser_to_camera.translation).norm() < 0.030);
  }
}

TEST_CASE("three views suffice for exact data, with a warning", "[calibration]") {
  const auto scene = testing::extrinsic_scene();
  auto views = views_from_true_planes(scene, 0.0, 1);
  views.resize(3);
  CHECK_FALSE(linear_extrinsic_estimate(views).has_value());
  const auto result = calibrate_extrinsic(views);
  CHECK(result.rms_mm < 1e-3);
  CHECK_FALSE(result.linear_estimate.has_value());
  CHECK(result.start != "linear");
  REQUIRE_FALSE(result.warnings.empty());
  CHECK_THAT(result.warnings.front(), Catch::Contains("3 views") && Catch::Contains("5 or more"));
}

TEST_CASE("degenerate view sets are refused with a reason", "[calibration]") {
  const auto scene = testing::extrinsic_scene();
  const auto views = views_from_true_planes(scene, utm_sigma_m, 5);

  SECTION("two views") {
    const std::vector<PlaneView> two(views.begin(), views.begin() + 2);
    CHECK_THROWS_WITH(calibrate_extrinsic(two),
                      Catch::Contains("2 view(s)") && Catch::Contains("at least 3"));
  }
  SECTION("parallel boards at different distances") {
    // The same board orientation moved along its normal: every plane is parallel.
    std::vector<PlaneView> parallel;
    for (int i = 0; i < 5; ++i) {
      PlaneView v = views[0];
      v.name = "parallel " + std::to_string(i);
      v.plane.distance += 0.3 * i;
      for (auto& p : v.laser_points) p *= v.plane.distance / views[0].plane.distance;
      parallel.push_back(v);
    }
    CHECK_THROWS_WITH(calibrate_extrinsic(parallel), Catch::Contains("parallel or coplanar"));
  }
  SECTION("two pairs of parallel planes") {
    const std::vector<PlaneView> pairs{views[0], views[1], views[0], views[1]};
    CHECK_THROWS_WITH(calibrate_extrinsic(pairs), Catch::Contains("parallel or coplanar"));
  }
  SECTION("a view with too few laser points") {
    auto short_view = views;
    short_view[2].laser_points.resize(2);
    CHECK_THROWS_WITH(calibrate_extrinsic(short_view),
                      Catch::Contains(short_view[2].name) && Catch::Contains("2 laser point(s)"));
  }
  SECTION("a plane that is not a plane") {
    auto bad = views;
    bad[1].plane.distance = -1.0;
    CHECK_THROWS_WITH(calibrate_extrinsic(bad),
                      Catch::Contains(bad[1].name) && Catch::Contains("distance > 0"));
  }
}

TEST_CASE("nearly parallel boards are accepted with a warning", "[calibration]") {
  const auto scene = testing::extrinsic_scene();
  auto views = views_from_true_planes(scene, 0.0, 1);
  // Tip every normal towards the first one until they leave a common plane by only a few degrees.
  const Eigen::Vector3d axis = views[0].plane.normal;
  for (auto& v : views) {
    v.plane.normal = (axis + 0.2 * (v.plane.normal - axis)).normalized();
  }
  ExtrinsicOptions options;
  options.initial_guess = scene.laser_to_camera;
  const auto result = calibrate_extrinsic(views, options);
  REQUIRE(result.normal_spread_deg > options.min_normal_spread_deg);
  REQUIRE(result.normal_spread_deg < options.warn_normal_spread_deg);
  bool warned = false;
  for (const auto& w : result.warnings) warned = warned || w.find("poorly determined") != std::string::npos;
  CHECK(warned);
}
